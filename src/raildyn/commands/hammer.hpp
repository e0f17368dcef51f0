#pragma once
/// @file
/// `raildyn hammer CASE -o OUT`: the simulated impact-hammer test as a
/// measurement (docs/input.md §16, docs/theory.md §7.3). The request is the
/// case read by load_hammer_case() (io/read_hammer.hpp).
///
/// For each hit point p (the [[hammer.hit]]s at p, H ≥ 1 of them): one
/// time-domain simulation per hit of the linear track at rest
/// (simulated_hammer_test, Newmark average acceleration, Δt = hammer.time_step,
/// record hammer.duration), the rail displacement u_s(t) at every sensor, and
/// the FRF by the H1 estimator over the hits on the FFT bins f_k = k/(N Δt),
///     α_ps(f) = Σ_i conj(F_i) U_s,i / Σ_i |F_i|²   [m/N],
/// then exactly mobility iω α and accelerance −ω² α (forces and displacements
/// positive downwards, docs/theory.md §0). The valid band of p is [0, f_v):
/// f_v the first bin above the peak of the mean force auto-spectrum
/// P(f) = (1/H) Σ |F_i(f)|² where P falls below its peak by hammer.valid_drop
/// [dB] (for a non-negative force history the peak is at f = 0, |F(f)| ≤ F(0));
/// peaks and troughs of |H| are reported inside it only. With hammer.roving
/// the EN 15461 decay rate from a roving sensor (roving_sensor_decay_rate) or
/// roving hammer (roving_decay_rate) test (solver/decay_rate.hpp).
///
/// Files: <quantity>.csv (f_Hz and per FRF <name>_abs_<unit>, _phase_rad,
/// _re_<unit>, _im_<unit>, the columns of `raildyn receptance`, bins
/// 0 < f ≤ hammer.f_max), hits.csv (t_s, per hit point its first hit's force
/// <p>_force_N and the rail acceleration at every sensor
/// <frf>_acc_m_per_s2), decay_rate.csv (roving; the columns of `raildyn
/// receptance`), summary.json.

#include <complex>
#include <string>
#include <vector>

#include "raildyn/io/read_hammer.hpp"

namespace raildyn {

/// One hit point's results.
struct HammerGroup {
  int point = 0;                                              ///< index into HammerSpec::points
  std::vector<int> hits;                                      ///< indices into HammerSpec::hits
  double valid_band_Hz = 0;                                   ///< f_v [Hz] (see above)
  double force_peak = 0;                                      ///< max_f √P(f) [N s]
  std::vector<std::vector<std::complex<double>>> receptance;  ///< [sensor][bin] α [m/N]
  std::vector<double> force;                                  ///< first hit's F(t_n) [N]
  std::vector<std::vector<double>> acceleration;              ///< [sensor][n] [m/s²]
};

struct HammerResult {
  double time_step = 0;     ///< [s]
  std::size_t samples = 0;  ///< per record
  std::size_t fft_length = 0;
  std::vector<double> f;         ///< written bins, 0 < f ≤ f_max [Hz]
  std::vector<std::size_t> bin;  ///< their FFT bin index
  std::vector<HammerGroup> groups;
  /// roving: per one-third-octave band (centre, nominal label) the decay rate [dB/m]
  std::vector<double> decay_centre_Hz, decay_rate;
  std::vector<std::string> decay_nominal;
  int dofs = 0;
  double wall_s = 0;
  std::vector<std::string> files;  ///< written besides summary.json
};

/// The value of quantity q of receptance a at ω = 2πf.
std::complex<double> hammer_quantity(FrfQuantity q, std::complex<double> a, double f);

/// Computes everything `raildyn hammer` reports (no files). `threads` ≥ 1
/// share the hit points (one simulation each) and the roving-hammer
/// positions; the results do not depend on it. @throws InputError, NumericalError.
HammerResult compute_hammer(const LoadedHammerCase& c, int threads = 1);

/// The summary document (summary.json; the Python `summary`). `case_file` is echoed.
nlohmann::ordered_json hammer_summary(const LoadedHammerCase& c, const std::string& case_file, const HammerResult& r);

/// The command: claims OUT first (an existing folder is refused at once),
/// computes, writes and commits; nothing is left behind on failure.
HammerResult hammer_command(const LoadedHammerCase& c, const std::string& case_file, const std::string& out,
                            bool overwrite, int threads = 1);

}  // namespace raildyn
