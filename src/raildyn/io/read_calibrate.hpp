#pragma once
/// @file
/// Reading a case for `raildyn calibrate` (docs/input.md §13): a receptance
/// case ([track] and [receptance], read exactly as for `raildyn receptance`;
/// its [[receptance.point]] names the measurement points) plus a [calibrate]
/// table — the parameters to fit (any numeric key path of the case, with
/// bounds and a start value), the measured data sets (CSV files: FRFs at a
/// pair of points, or an EN 15461 decay rate per one-third-octave band), the
/// residual, and the track model. The command is commands/calibrate.hpp.
///
/// Measured FRF file: a CSV (io/signal_csv.hpp) with `f_Hz` and one column
/// `<prefix>abs_<unit>` of |H|, the unit naming the quantity: m_per_N
/// (receptance), m_per_s_per_N (mobility), m_per_s2_per_N (accelerance);
/// optionally `<prefix>phase_rad` and `<prefix>coherence` (γ², 0 … 1).
/// <prefix> is `column` + "_" (data.column), or empty; these are the columns
/// `raildyn receptance` writes, so its receptance.csv can be read as is.
/// Decay-rate file: `f_nominal_Hz` (or `f_centre_Hz`) and
/// `decay_rate_dB_per_m` (as `raildyn receptance` writes decay_rate.csv).
///
/// Every bad input throws InputError naming file:line:key (or file:line:column
/// for a data file): NaN or text in a data file, frequencies not strictly
/// increasing (unsorted or duplicated), |H| ≤ 0, a band outside the data, a
/// parameter key that does not exist or is not numeric, bounds not
/// 0 < lower < upper, a start value outside its bounds.

#include <complex>
#include <string>
#include <vector>

#include "raildyn/analysis/octave.hpp"
#include "raildyn/core/names.hpp"
#include "raildyn/io/case_reader.hpp"

namespace raildyn {

/// What is minimised (docs/theory.md §12.2), per measured frequency k:
/// dB: L_model − L_meas with L = 20 log10 |H| [dB];
/// complex: 20/ln 10 · (Re, Im) of (H_model − H_meas)/|H_meas| (two residuals, in dB for small errors);
/// dB_phase: the dB residual and 20/ln 10 · wrap(arg H_model − arg H_meas) (two residuals).
/// Decay-rate data always give 20 log10(DR_model / DR_meas) [dB] per band.
enum class CalibrateResidual { dB, complex, dB_phase };

template <>
struct EnumNames<CalibrateResidual> {
  static constexpr std::array<NamedValue<CalibrateResidual>, 3> table{{{CalibrateResidual::dB, "dB"},
                                                                       {CalibrateResidual::complex, "complex"},
                                                                       {CalibrateResidual::dB_phase, "dB+phase"}}};
};

/// One fitted parameter: a numeric key of the case, in SI.
struct CalibrateParameter {
  std::string key;              ///< dotted path as for --set, e.g. "track.pad.stiffness"
  double start = 0;             ///< SI
  double lower = 0, upper = 0;  ///< SI, 0 < lower ≤ start ≤ upper
  std::string unit;             ///< SI unit of the value ("N/m", "" for a plain number)
  std::string where;            ///< "file:line: " of its [[calibrate.parameter]]
};

enum class CalibrateDataKind { frf, decay_rate };

/// One measured data set, restricted to its band.
struct CalibrateData {
  std::string name;
  std::string file;  ///< as resolved (relative to the case file's folder)
  CalibrateDataKind kind = CalibrateDataKind::frf;
  int excitation = 0, response = 0;  ///< frf: indices into receptance.points
  FrfQuantity quantity = FrfQuantity::receptance;
  std::vector<double> f;                         ///< [Hz]: frf the measured frequencies; decay the bands' centres
  std::vector<double> magnitude;                 ///< frf |H| [m/N, m/(s N), m/(s² N)]; decay DR [dB/m]
  std::vector<double> phase;                     ///< frf arg H [rad]; empty if the file has none
  std::vector<double> weight;                    ///< per point: data.weight × coherence weight
  std::vector<analysis::ThirdOctaveBand> bands;  ///< decay only: the band of each value
  double band_min = 0, band_max = 0;             ///< [Hz] as used
};

struct CalibrateSpec {
  std::vector<CalibrateParameter> parameters;
  std::vector<CalibrateData> data;
  CalibrateResidual residual = CalibrateResidual::dB;
  bool infinite = false;  ///< rail = "infinite": FRFs of the periodic track continuing [track]
  int starts = 8;
  int max_iterations = 100;
  double correlation_limit = 0.95;
};

/// A calibrate case as read: the base track case (start values applied), the
/// [calibrate] table, and what is needed to rebuild the case for other values.
struct LoadedCalibrateCase {
  LoadedTrackCase base;  ///< with every parameter at its start value
  CalibrateSpec calibrate;
  std::string text, name;              ///< the case file's text and name
  std::vector<std::string> overrides;  ///< --set of the command line
  std::vector<std::string> notes;
  nlohmann::ordered_json effective;  ///< effective input of [calibrate]
};

/// Reads a calibrate case file with the overrides applied. @throws InputError.
LoadedCalibrateCase load_calibrate_case(const std::string& path, const std::vector<std::string>& overrides = {});
/// Same, from TOML text; `name` names the file in messages and data files are relative to its folder.
LoadedCalibrateCase load_calibrate_case_text(const std::string& text, const std::string& name,
                                             const std::vector<std::string>& overrides = {});

/// The "key=value" overrides that set the parameters to `values` (SI, 17 digits).
std::vector<std::string> parameter_overrides(const CalibrateSpec& spec, const std::vector<double>& values);

/// The track case with the parameters at `values` (SI), read as `raildyn
/// receptance` reads it. @throws InputError if the values make it invalid.
LoadedTrackCase calibrated_track_case(const LoadedCalibrateCase& c, const std::vector<double>& values);

/// The case file with the parameters at `values` and without [calibrate], as
/// TOML text (comments are not kept; a header comment names the source), to be
/// run by `raildyn run` or `raildyn receptance` as it stands.
std::string fitted_case_text(const LoadedCalibrateCase& c, const std::vector<double>& values,
                             const std::string& header);

}  // namespace raildyn
