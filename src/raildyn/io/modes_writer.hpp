#pragma once
/// @file
/// The result of `raildyn modes` (commands/modes.hpp computes it) and how it
/// is written (docs/theory.md §9, docs/input.md §9). Every output name (file,
/// column, JSON key) is spelled here and nowhere else.
///
/// Files:
///   - modes.csv: mode, f_Hz, omega_rad_per_s, rail_energy_share,
///     sleeper_energy_share, ballast_energy_share, midspan_share,
///     rail_sleeper_correlation (solver/modes.hpp ModeParticipation);
///   - mode_shapes.csv: x_m (every rail node), then mode_1, mode_2, … the rail
///     displacement of each M-normalised mode [m/√kg];
///   - summary.json: the modes, the classic resonances named with a reason,
///     track data, conventions and the input echo;
/// and with complex modes requested (docs/theory.md §9.1):
///   - complex_modes.csv: mode, kind (pair / real), lambda_re_per_s,
///     lambda_im_per_s, f_natural_Hz, f_damped_Hz, damping_ratio,
///     backward_error (solver/complex_modes.hpp);
///   - complex_mode_shapes.csv (if asked): x_m, then mode_k_re, mode_k_im, the
///     rail displacement of each normalised shape φᵀ(2λM + C)φ = 1 [√(m/(N s))].
/// Writing throws std::runtime_error.

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "raildyn/io/result_writer.hpp"
#include "raildyn/solver/complex_modes.hpp"
#include "raildyn/solver/modes.hpp"

namespace raildyn {

/// The complex modes found (pairs first, then the over-damped real modes).
struct ComplexModesResult {
  ComplexModes modes;
  double f_min = 0, f_max = 0;                                 ///< the band searched [Hz]
  std::optional<double> damping_ratio_min, damping_ratio_max;  ///< over the pairs (none without pairs)
  /// With shapes requested: rail displacement at every rail node (rows) of
  /// every mode (columns, pairs then real), real and imaginary parts.
  std::optional<Eigen::MatrixXd> rail_shapes_re, rail_shapes_im;
  double wall_s = 0;
};

/// Everything `raildyn modes` computed.
struct ModesResult {
  ModeOptions request;                           ///< as asked (f_max may be +inf)
  Eigen::VectorXd f, omega;                      ///< per mode [Hz], [rad/s]
  std::vector<ModeParticipation> participation;  ///< per mode
  std::vector<ClassicResonance> classic;
  std::vector<double> nodes;    ///< rail node positions [m]
  Eigen::MatrixXd rail_shapes;  ///< nodes × modes: rail displacement [m/√kg]
  std::optional<ComplexModesResult> complex;
  int dofs = 0, shifts = 0, supports = 0, rail_elements = 0;
  double length_m = 0;             ///< track length [m]
  double wall_s = 0;               ///< real modes [s]
  std::vector<std::string> files;  ///< written besides summary.json, in order
  /// How a nonlinear track was linearised (linearisation_note); "" for a linear track.
  std::string linearisation;
};

/// What summary.json echoes of the case.
struct CaseEcho {
  std::string title, case_file;
  nlohmann::ordered_json effective;
  std::vector<std::string> notes;
};

/// The files `raildyn modes` writes besides summary.json.
std::vector<std::string> modes_files(bool complex, bool complex_shapes);

/// The summary document (summary.json).
nlohmann::ordered_json modes_summary(const ModesResult& r, const CaseEcho& echo);

/// Writes r.files and summary.json into `folder` (not committed).
void write_modes(const OutputFolder& folder, const ModesResult& r, const CaseEcho& echo);

}  // namespace raildyn
