#pragma once
/// @file
/// The result of `raildyn calibrate` (commands/calibrate.hpp computes it) and
/// how it is written (docs/input.md §13.3). Every output name is spelled here
/// and in calibrate_writer.cpp only.
///
/// Files in OUT:
///   - `calibration.json`: per parameter the fitted value with its unit, the
///     1-σ interval [p̂ e^{−σ}, p̂ e^{σ}] (σ of ln p), start and bounds; the
///     correlation matrix; the pairs with |ρ| > correlation_limit and which
///     measurement would separate them; per data set the residual rms [dB]
///     overall and per one-third-octave band, the runs test of the residual
///     signs; the starts (start and end values, cost, iterations, whether
///     each reached the best optimum), the evaluations, the `--set` lines of
///     the fitted values; conventions and the effective [calibrate] input.
///   - `fit.csv`: one row per data set and frequency: `dataset`, `f_Hz`,
///     `measured_level`, `fitted_level`, `level_unit` (FRFs: dB re 1 m/N,
///     m/(s N) or m/(s² N); decay rates: dB/m), `residual_dB` (fitted −
///     measured level for FRFs; 20 log10 of the ratio for decay rates),
///     `measured_phase_rad`, `fitted_phase_rad` (empty without a measured
///     phase or for decay rates), `weight`.
///   - `fitted.toml`: the case with the fitted values and without [calibrate]
///     (`raildyn run` / `raildyn receptance` read it as it stands).
/// Writing throws EnvironmentError (write_text_file).

#include <complex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "raildyn/io/read_calibrate.hpp"
#include "raildyn/io/result_writer.hpp"
#include "raildyn/solver/least_squares.hpp"

namespace raildyn {

struct CalibratedParameter {
  double value = 0;          ///< p̂ (SI)
  double log_sigma = 0;      ///< σ of ln p (inf if not determined)
  double low = 0, high = 0;  ///< 1-σ interval [p̂ e^{−σ}, p̂ e^{σ}] (SI)
  bool at_bound = false;
};

/// The rms of the residuals of a data set in one one-third-octave band.
struct BandResidual {
  double nominal_Hz = 0;
  int count = 0;
  double rms_dB = 0;
  /// Σ r² / σ̃² over the band exceeds the χ²_count quantile at kMisfitZ standard
  /// deviations (σ̃² = median r² / 0.455 of the data set, a scale that a local
  /// misfit does not inflate): the model misses something in this band.
  bool misfit = false;
};

/// One-sided normal quantile of the band misfit test (p ≈ 3e-5 per band).
inline constexpr double kMisfitZ = 4.0;

struct CalibratedData {
  std::vector<double> fitted;        ///< |H| or DR at the data's frequencies (same unit as measured)
  std::vector<double> fitted_phase;  ///< arg H [rad] (FRFs; empty for decay rates)
  std::vector<double> residual_dB;   ///< fitted − measured level [dB]
  double rms_dB = 0;                 ///< rms of residual_dB
  std::vector<BandResidual> bands;
  /// Wald–Wolfowitz runs test of the signs of residual_dB: z = (R − E R)/σ_R;
  /// z < kSystematicRunsZ, or any band's misfit: the residuals are systematic
  /// (the model misses a feature of the data), not noise.
  double runs_z = 0;
  bool systematic = false;
};

/// z below which the residual signs of a data set count as systematic (p ≈ 0.1 %, one-sided).
inline constexpr double kSystematicRunsZ = -3.0;

struct CorrelatedPair {
  int i = 0, j = 0;
  double rho = 0;
  std::string hint;  ///< which additional measurement would separate them
};

struct CalibrateResult {
  std::vector<CalibratedParameter> parameters;  ///< in CalibrateSpec::parameters order
  std::vector<CalibratedData> data;             ///< in CalibrateSpec::data order
  LeastSquaresFit fit;
  std::vector<CorrelatedPair> correlated;
  std::vector<std::string> set;  ///< "key=value" of the fitted values (for --set)
  std::string fitted_toml;       ///< fitted.toml
  std::vector<std::string> warnings;
  double residual_rms = 0;  ///< rms of all weighted residuals (= s for many residuals) [dB]
  long residual_count = 0;
  double wall_s = 0;
  std::vector<std::string> files;  ///< written into OUT, in order
};

/// Files written into OUT, in order.
std::vector<std::string> calibrate_files();

/// calibration.json (also the Python result's `summary`).
nlohmann::ordered_json calibration_json(const LoadedCalibrateCase& c, const std::string& case_file,
                                        const CalibrateResult& r);

/// fit.csv as text.
std::string fit_csv(const LoadedCalibrateCase& c, const CalibrateResult& r);

/// Writes calibration.json, fit.csv and fitted.toml into `folder` (not committed).
void write_calibration(const OutputFolder& folder, const LoadedCalibrateCase& c, const std::string& case_file,
                       const CalibrateResult& r);

}  // namespace raildyn
