#pragma once
/// @file
/// Simulated impact-hammer test of the linear track (docs/theory.md §7.3):
/// a point force pulse F(t) on the rail at x_force, the track (no vehicle)
/// integrated in time by Newmark's average-acceleration scheme (§6), the rail
/// displacement recorded at sensor points, and the receptance estimated as the
/// ratio of discrete Fourier transforms H(f) = U(f)/F(f) — exactly as one
/// would process a measured hammer test. The direct solve of the same FE track
/// is track_receptance (frequency_response.hpp); the two agree within the
/// valid band up to Newmark's period elongation, see §7.3.

#include <complex>
#include <vector>

#include "raildyn/track/track.hpp"

namespace raildyn {

struct HammerOptions {
  double time_step = 1e-5;  ///< Δt [s], > 0 (sampling interval of the records)
  double duration = 0.2;    ///< record length T [s] ≥ Δt: long enough for the response to decay
  /// Default pulse (used when `force_histories` is empty): one half-sine hit
  ///     F(t) = F0 sin(π t / T_p) for 0 ≤ t ≤ T_p, 0 afterwards,
  /// whose spectrum |F(f)| = (2 F0 T_p/π) |cos(π f T_p)| / |1 − (2 f T_p)²| is
  /// flat (within 10 %) up to f ≈ 0.33/T_p, falls to 10 % of F(0) at ≈ 1.30/T_p
  /// and has its first zero at 1.5/T_p.
  double pulse_duration = 2e-4;  ///< T_p [s], > 0
  double peak_force = 1e3;       ///< F0 [N], ≠ 0
  /// User-given hits: force samples F(t_n), t_n = n Δt, n = 0, 1, … [N], each
  /// of at most duration/Δt + 1 samples (zero afterwards). Several hits are
  /// averaged with the H1 estimator H = Σ conj(F_i) U_i / Σ |F_i|².
  std::vector<std::vector<double>> force_histories;
  /// Exponential window w(t) = e^{−t/τ} applied to force and response records
  /// before the FFT [s]; 0 = no window. It adds an apparent damping
  /// (a mode at ω_n shows ζ + 1/(τ ω_n)); no correction is applied.
  double window_decay = 0;
  /// Valid band: frequencies below the first one where |F(f)| < fraction·|F(0)|.
  double valid_fraction = 0.1;
};

struct HammerTestResult {
  double time_step = 0;           ///< Δt [s]
  std::size_t fft_length = 0;     ///< N_fft (record zero-padded to a 2^a 3^b 5^c size)
  std::vector<double> frequency;  ///< f_k = k/(N_fft Δt), k = 0 … N_fft/2 [Hz]
  /// frf[s][k]: receptance U_s(f_k)/F(f_k) at sensor s [m/N] (H1 average over hits).
  std::vector<std::vector<std::complex<double>>> frf;
  /// Force spectrum of the (first) hit, F(f_k) = Δt Σ_n F_n w_n e^{−2πi f_k t_n} [N s].
  std::vector<std::complex<double>> force_spectrum;
  /// Mean force auto-spectrum over the hits, (1/H) Σ_i |F_i(f_k)|² [N² s²]
  /// (the denominator of the H1 estimate over H; the averaged spectrum whose
  /// drop from its peak gives a measured hammer test's valid band).
  std::vector<double> force_power;
  /// Upper limit of the valid band [Hz]: the first bin frequency where
  /// |F(f)| < valid_fraction·|F(0)| (the Nyquist frequency if there is none).
  double valid_band = 0;
  /// Records of the (first) hit at t_n = n Δt, n = 0 … duration/Δt:
  /// force [N], rail displacement [m] (with the element bubble term for a
  /// sensor in the loaded element) and acceleration [m/s²] (nodal
  /// interpolation only) per sensor.
  std::vector<double> force;
  std::vector<std::vector<double>> displacement, acceleration;
};

/// Simulated hammer test: force at x_force, sensors at x_sensors (all on the
/// rail). The track starts at rest; K̂ = K + a1 C + a0 M is factorised once
/// (band LDLᵀ, BandedCholesky) and each step is one solve with the load
/// N(x_force)·F(t); all hits at once, one column each (simulated_hammer_tests).
/// C = Track::damping(), the time-domain model: a rail loss factor η enters as
/// η/ω_ref K_rail, so the FRF measured here equals the direct receptance only
/// at f_ref where the rail's damping matters (docs/theory.md §1.10).
/// @throws InputError for invalid options, std::out_of_range for a
///         point off the rail, NumericalError if K̂ or M cannot be factorised.
HammerTestResult simulated_hammer_test(const Track& track, double x_force, std::vector<double> x_sensors,
                                       const HammerOptions& options = {});

/// The hits at one point of simulated_hammer_tests.
struct HammerPointHits {
  double x = 0;  ///< hit point on the rail [m]
  /// Force samples per hit, as HammerOptions::force_histories; empty: one hit
  /// with the options' default half-sine pulse.
  std::vector<std::vector<double>> force_histories;
};

/// simulated_hammer_test at several hit points with the same sensors and
/// options (options.force_histories is not read: each point brings its own),
/// all hits marched in ONE Newmark loop: the track is linear and every hit
/// has the same K̂, so the state is a block with one column per distinct hit
/// (hits with the same point and force history are simulated once), K̂ is
/// factorised once (BandedCholesky) and each step is one block product with M
/// and with C and one block solve (banded.hpp: every column gets the
/// operations of a one-column step, so a result does not depend on which hits
/// share the block nor on `threads`, the number of blocks marched side by
/// side). Returns per point what simulated_hammer_test with that point's
/// histories returns (it is this function with one point).
/// @throws as simulated_hammer_test; InputError if `points` is empty.
std::vector<HammerTestResult> simulated_hammer_tests(const Track& track, const std::vector<HammerPointHits>& points,
                                                     std::vector<double> x_sensors, const HammerOptions& options = {},
                                                     int threads = 1);

}  // namespace raildyn
