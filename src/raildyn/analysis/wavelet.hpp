#pragma once
/// @file
/// Continuous wavelet transform (CWT) with the Morlet wavelet, normalised as in
/// Torrence & Compo (1998), "A practical guide to wavelet analysis", Bull. Amer.
/// Meteor. Soc. 79(1), 61–78 (T&C below) — the normalisation used by Grinsted et
/// al. (2004) and hence by seed paper 001 (Tao & Zhang 2022, Eq. 4, Fig. 4).
/// Full derivation, units and references: docs/analysis.md §2.
///
/// ## Definitions (T&C Eqs. 1–6, Table 1)
///
/// Mother wavelet (ω0 = 6 by default):
///
///     ψ0(η) = π^{-1/4} e^{iω0η} e^{-η²/2}
///
/// Signal x_n, n = 0 … N−1, sampled at fs = 1/δt [Hz]; its mean is removed and it
/// is zero-padded to N_pad (below). With x̂_k = (1/N_pad) Σ_n x_n e^{−2πikn/N_pad}
/// and ω_k = 2πk/(N_pad δt) for k ≤ N_pad/2, −2π(N_pad−k)/(N_pad δt) otherwise:
///
///     W_n(s) = Σ_k x̂_k ψ̂*(s ω_k) e^{iω_k n δt}
///     ψ̂(sω)  = √(2π s/δt) π^{-1/4} H(ω) e^{−(sω − ω0)²/2}       (H: Heaviside, H(0) = 0)
///
/// which is the FFT form of the direct sum (T&C Eq. 2 with the unit-energy
/// normalisation of Eq. 3 / 6)
///
///     W_n(s) = Σ_{n'} x_{n'} √(δt/s) ψ0*((n' − n) δt / s).
///
/// The two agree to the Morlet's negative-frequency tail, |ψ̂0(ω ≤ 0)| ≤ e^{−ω0²/2}
/// (1.5e-8 for ω0 = 6), which H(ω) removes, and provided ψ̂(sω) is negligible
/// above the Nyquist frequency (true for f ≲ fs/4.5 at ω0 = 6).
///
/// Scale s [s] ↔ Fourier period λ [s] ↔ frequency f = 1/λ [Hz] (T&C Table 1):
///
///     λ = 4π s / (ω0 + √(2 + ω0²))          (λ = 1.0330 s for ω0 = 6)
///
/// Units: with this normalisation W has the unit of x ("unit") and the wavelet
/// power |W_n(s)|² has unit²; the power normalised by the variance σ² of x is
/// dimensionless and has expectation 1 at every scale for white noise (T&C §3f).
/// A pure tone A cos(2π f0 t) has, away from the edges, the constant power
///
///     |W(s)|² = (A²/4) (2π s/δt) π^{-1/2} e^{−(2π f0 s − ω0)²},
///
/// which peaks over s exactly at f(s) = f0, where |W|²/σ² = (fs/f0) C(ω0),
/// C(ω0) = u e^{−(u − ω0)²}/(2√π), u = (ω0 + √(2 + ω0²))/2; C(6) = 1.70420…
/// (the power of a tone grows ∝ s: T&C's normalisation is energy-, not
/// amplitude-preserving).
///
/// ## Zero padding (CwtPadding)
///
/// `linear` (default): N_pad ≥ N + ⌈8 min(s_max, s_coi)/δt⌉, s_coi = (N−1)δt/(2√2)
/// the largest scale with any sample outside the cone of influence. For every
/// scale up to s_coi the circular convolution of the FFT then equals the linear
/// sum above with x = 0 outside the record (the wavelet envelope e^{−η²/2} is
/// < 1e-13 beyond |η| = 8); larger scales lie wholly inside the COI and may see
/// some wrap-around. N_pad ≤ ≈ 3.9 N. `fast`: N_pad = the next fast size ≥ N only
/// (T&C pad to the next power of two), which is circular — the ends wrap — when N
/// is already a fast size. In both cases N_pad = m · fast_size(⌈N_min/m⌉),
/// m = decimation.
///
/// ## Cone of influence (T&C §3g)
///
/// For the Morlet the e-folding time of the wavelet power at scale s is √2 s.
/// At sample n, d_n = min(n, N−1−n) δt is the distance to the nearest edge; the
/// COI is the region √2 s > d_n, i.e. λ > λ_coi,n = (λ/s)/√2 · d_n, i.e.
/// f < f_coi,n = 1/λ_coi,n. "Inside the COI" (edge effects important, T&C's
/// cross-hatched region) is `true` in the mask.
///
/// ## Cost and memory
///
/// One real FFT of length N_pad, then per frequency one inverse complex FFT of
/// length N_pad/m (plans cached in fft.hpp). Decimation by m keeps the samples
/// n = 0, m, 2m, … and is exact: the spectrum is folded to N_pad/m bins before
/// the inverse FFT, so it also divides the per-frequency cost by m. Stored
/// output: N_f × ⌈N/m⌉ × (8 B power + 16 B coefficients unless power_only);
/// workspace ≈ 32 B × N_pad during the forward FFT, then 16 B × (N_pad/2 +
/// 2 N_pad/m). cwt_visit() streams rows without storing them (e.g. a global
/// spectrum of 10^6 samples × 100 frequencies in ≈ 40 MB instead of 800 MB of
/// power). Everything is double precision (no float storage).
///
/// Errors: InputError naming the argument, its value and the valid
/// range (empty signal, non-finite samples, fs not finite and > 0, frequencies
/// not in (0, fs/2], ω0 not in [5, 1000], decimation 0, …).

#include <complex>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>
#include "raildyn/core/names.hpp"

namespace raildyn::analysis {

/// Fourier factor of the Morlet wavelet, λ/s = 4π/(ω0 + √(2 + ω0²)) [-] (1.0330 for ω0 = 6).
double morlet_fourier_factor(double omega0 = 6.0);

/// Scale s [s] whose Fourier frequency is `frequency` [Hz]: s = 1/(f · λ/s).
double morlet_scale(double frequency, double omega0 = 6.0);

/// Fourier frequency f [Hz] of scale `scale` [s]: f = 1/(s · λ/s).
double morlet_frequency(double scale, double omega0 = 6.0);

/// `count` ≥ 2 frequencies [Hz], geometrically spaced from f_min to f_max (both
/// included, ascending); 0 < f_min < f_max.
std::vector<double> log_spaced_frequencies(double f_min, double f_max, std::size_t count);

/// T&C dyadic scale grid s_j = s0 · 2^{j·dj} [s], j = 0 … count−1 (ascending);
/// s0 > 0 [s], dj > 0 [-], count ≥ 1. T&C's defaults are s0 = 2δt, dj = 0.25 (or
/// smaller) and count = 1 + ⌊log2(Nδt/s0)/dj⌋.
std::vector<double> dyadic_scales(double s0, double dj, std::size_t count);

/// Frequencies [Hz] of the given scales [s] (same order): morlet_frequency element-wise.
std::vector<double> frequencies_from_scales(std::span<const double> scales, double omega0 = 6.0);

/// How far the signal is zero-padded before the FFT (see the file comment).
enum class CwtPadding {
  linear,  ///< N_pad ≥ N + ⌈8 min(s_max, s_coi)/δt⌉: equals the linear sum (default)
  fast,    ///< N_pad ≥ N only (next fast size): circular when N is already fast
};

/// Which arrays cwt() keeps.
enum class CwtOutput {
  coefficients_and_power,  ///< W and |W|² (N_f × N_t × 24 B)
  power_only,              ///< |W|² only (N_f × N_t × 8 B); `coefficients` stays empty
};

/// Unit of the stored power.
enum class PowerNormalisation {
  none,      ///< |W|² [unit²] (T&C's wavelet power)
  variance,  ///< |W|²/σ² [-] (T&C's plots; 1 for white noise). σ = 0 throws.
};

/// Options of the transform; all have defaults.
struct CwtOptions {
  double omega0 = 6.0;                      ///< Morlet ω0 [-], in [5, 1000]
  CwtPadding padding = CwtPadding::linear;  ///< zero padding, see above
  std::size_t decimation = 1;               ///< m ≥ 1: keep samples 0, m, 2m, … [-]
  CwtOutput output = CwtOutput::coefficients_and_power;
  PowerNormalisation normalisation = PowerNormalisation::none;  ///< of `power` only
};

/// Result of cwt(). Row j ↔ frequencies[j], column c ↔ input sample n = c·decimation.
/// 2-D arrays are row-major: element (j, c) at index j·n_times() + c.
struct CwtResult {
  double sample_rate = 0.0;       ///< fs of the input [Hz]
  std::size_t n_samples = 0;      ///< N, input length [-]
  std::size_t decimation = 1;     ///< m [-]
  std::size_t padded_length = 0;  ///< N_pad used by the FFT [-]
  double omega0 = 6.0;            ///< Morlet ω0 [-]
  double mean = 0.0;              ///< mean of x, removed before the transform [unit]
  double variance = 0.0;          ///< σ² of x, Σ(x − mean)²/(N − 1) (0 if N = 1) [unit²]
  PowerNormalisation normalisation = PowerNormalisation::none;  ///< unit of `power`

  std::vector<double> time;                        ///< t_c = c·m/fs [s], size N_t = ⌈N/m⌉
  std::vector<double> frequencies;                 ///< f_j as given [Hz], size N_f
  std::vector<double> scales;                      ///< s_j = morlet_scale(f_j) [s]
  std::vector<std::complex<double>> coefficients;  ///< W_n(s_j) [unit]; empty if power_only
  std::vector<double> power;                       ///< |W|² [unit²] or |W|²/σ² [-]
  std::vector<double> coi_time;                    ///< d_n = min(n, N−1−n)/fs, distance to the nearest edge [s]
  std::vector<double> coi_period;                  ///< λ_coi = (λ/s)/√2 · d_n, Fourier period at the COI edge [s]
  std::vector<double> coi_frequency;               ///< f_coi = 1/λ_coi [Hz] (+inf at the two edge samples)

  std::size_t n_frequencies() const { return frequencies.size(); }
  std::size_t n_times() const { return time.size(); }
  /// Power at (frequency row j, column c); unchecked.
  double power_at(std::size_t j, std::size_t c) const { return power[j * time.size() + c]; }
  /// True if (j, c) is inside the cone of influence (edge effects important): √2 s_j > d_n.
  bool in_coi(std::size_t j, std::size_t c) const;
};

/// CWT of x (sampled at fs [Hz]) at the given frequencies [Hz] (any order, each in
/// (0, fs/2]). Throws InputError on invalid input (see file comment).
CwtResult cwt(std::span<const double> x, double fs, std::span<const double> frequencies,
              const CwtOptions& options = {});

/// Streaming form: calls visit(j, W_j) once per frequency, in the given order, with
/// the (decimated) coefficient row W_j of size ⌈N/m⌉ [unit]; the span is valid only
/// during the call. Nothing N_f × N_t is stored; options.output and
/// options.normalisation are ignored (rows are always raw coefficients).
void cwt_visit(std::span<const double> x, double fs, std::span<const double> frequencies, const CwtOptions& options,
               const std::function<void(std::size_t, std::span<const std::complex<double>>)>& visit);

/// Row-major N_f × N_t mask, 1 inside the COI (edge-affected, √2 s_j > d_n), 0 outside.
std::vector<std::uint8_t> coi_mask(const CwtResult& result);

/// Local wavelet spectrum: power at every frequency at the stored column nearest to
/// time t [s] (same unit as `power`); t must lie in [0, (N−1)/fs].
std::vector<double> local_spectrum(const CwtResult& result, double t);

/// Global wavelet spectrum (T&C Eq. 22): time average of the stored power per
/// frequency (same unit as `power`). With exclude_coi, only columns outside the COI
/// are averaged; a row with none gives NaN.
std::vector<double> global_spectrum(const CwtResult& result, bool exclude_coi = false);

/// Time-averaged spectrum over the stored columns with t in [t_begin, t_end] [s]
/// (T&C Eq. 23, over the columns kept). Requires t_begin ≤ t_end and at least one
/// column in the window.
std::vector<double> time_averaged_spectrum(const CwtResult& result, double t_begin, double t_end);

}  // namespace raildyn::analysis

namespace raildyn {

/// Names of the cwt() options (the Python module's keywords).
template <>
struct EnumNames<analysis::CwtPadding> {
  static constexpr std::array<NamedValue<analysis::CwtPadding>, 2> table{
      {{analysis::CwtPadding::linear, "linear"}, {analysis::CwtPadding::fast, "fast"}}};
};
template <>
struct EnumNames<analysis::CwtOutput> {
  static constexpr std::array<NamedValue<analysis::CwtOutput>, 2> table{
      {{analysis::CwtOutput::coefficients_and_power, "coefficients_and_power"},
       {analysis::CwtOutput::power_only, "power_only"}}};
};
template <>
struct EnumNames<analysis::PowerNormalisation> {
  static constexpr std::array<NamedValue<analysis::PowerNormalisation>, 2> table{
      {{analysis::PowerNormalisation::none, "none"}, {analysis::PowerNormalisation::variance, "variance"}}};
};

}  // namespace raildyn
