#pragma once
/// @file
/// `raildyn calibrate CASE -o OUT`: fits track parameters to measured FRFs
/// (receptance, mobility, accelerance) and decay rates, with uncertainties
/// (docs/theory.md §12, docs/input.md §13). The request is the case read by
/// load_calibrate_case() (io/read_calibrate.hpp); the result is a
/// CalibrateResult (io/calibrate_writer.hpp, which lists the files).
///
/// Model of a parameter vector p: the case is read again with the parameters
/// set to p (exactly as `--set key=value` would), and
///   - FRF data: the FRF between the data set's points on the finite FE track
///     (solver/frequency_response.hpp; the unloaded tangent of a nonlinear
///     track) or, with calibrate.rail = "infinite", on the infinite periodic
///     track continuing it (solver/periodic_track.hpp), converted to the
///     measured quantity (mobility iωα, accelerance −ω²α);
///   - decay-rate data: the EN 15461 decay rate of the infinite periodic track
///     loaded at mid-span (solver/decay_rate.hpp), 10 frequencies per band.
/// Residuals (CalibrateResidual) times the data's weights are minimised over
/// ln p in the bounds by solver/least_squares.hpp (multistart, covariance).
///
/// Pairs of parameters with |ρ| > correlation_limit are listed with a hint:
/// with only direct FRFs, the decay rate or a transfer FRF (response at
/// another point); with FRFs but no decay rate, the decay rate; with a decay
/// rate but no transfer FRF, a transfer FRF; otherwise an FRF at another
/// position or over a wider band.

#include <string>

#include "raildyn/io/calibrate_writer.hpp"
#include "raildyn/io/read_calibrate.hpp"

namespace raildyn {

/// The model's values for each data set at p (SI): per data set, the complex
/// FRF (decay rates: the rate as a real number) at its frequencies.
/// @throws InputError if p makes the case invalid, NumericalError (singular).
std::vector<std::vector<std::complex<double>>> calibration_model(const LoadedCalibrateCase& c,
                                                                 const std::vector<double>& p);

/// The weighted residual vector at p (CalibrateResidual, docs/theory.md §12.2).
Eigen::VectorXd calibration_residuals(const LoadedCalibrateCase& c, const std::vector<double>& p);

/// Fits (no files); `threads` ≥ 1 workers share the starts (the result does
/// not depend on it, except wall_s). @throws InputError, NumericalError.
CalibrateResult compute_calibration(const LoadedCalibrateCase& c, int threads = 1);

/// The command: claims OUT first, fits, writes OUT (io/calibrate_writer.hpp)
/// under a temporary name and moves it into place; nothing is left on failure.
CalibrateResult calibrate_command(const LoadedCalibrateCase& c, const std::string& case_file, const std::string& out,
                                  bool overwrite, int threads = 1);

}  // namespace raildyn
