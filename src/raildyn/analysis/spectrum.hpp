#pragma once
/// @file
/// Spectra of sampled signals: data windows, the amplitude spectrum (scaled
/// DFT) and Welch's averaged power spectral density. Definitions, units and
/// references: docs/analysis.md §1.
///
/// Common conventions
///   - x_n, n = 0 … N−1, sampled at fs [Hz]; t_n = n/fs. "unit" is the unit of
///     x (m, m/s², N, …); any independent variable works (fs in samples/m gives
///     spatial frequencies in 1/m).
///   - DFT as in fft.hpp: X_k = Σ_n x_n e^{−2πi kn/N}, f_k = k·fs/N,
///     k = 0 … ⌊N/2⌋ (one-sided; the negative frequencies are folded in).
///   - Every function is pure: no globals, no hidden state (FFT plans are
///     cached by fft.cpp, which does not change any result).
///   - Invalid arguments throw InputError with a message naming
///     the function, the argument, its value and the valid range, e.g.
///     "welch_psd: segment length 0 must be >= 2".

#include <cstddef>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "raildyn/analysis/fft.hpp"
#include "raildyn/core/names.hpp"

namespace raildyn::analysis {

// ---------------------------------------------------------------- windows --

/// Data windows, all of the generalised cosine form
///     w_n = Σ_j (−1)^j a_j cos(2π j n / D),   n = 0 … L−1,
/// with D = L (periodic, "DFT-even", the default for spectral analysis and
/// scipy.signal.get_window's default) or D = L − 1 (symmetric, filter design):
///     rectangular  a = {1}                 (scipy "boxcar")
///     hann         a = {0.5, 0.5}
///     hamming      a = {0.54, 0.46}
///     blackman     a = {0.42, 0.5, 0.08}
/// Reference: F. J. Harris, "On the use of windows for harmonic analysis with
/// the discrete Fourier transform", Proc. IEEE 66 (1978) 51–83.
enum class Window { rectangular, hann, hamming, blackman };

/// "rectangular", "hann", "hamming" or "blackman".
std::string_view to_string(Window window);

/// Inverse of to_string (exact, lower case).
/// @throws InputError "unknown window 'hanning' (valid: rectangular,
///         hann, hamming, blackman)".
Window parse_window(std::string_view name);

/// The L window values w_0 … w_{L−1} (periodic: D = L; symmetric: D = L − 1;
/// a symmetric window of length 1 is {1}).
/// @throws InputError if length == 0.
std::vector<double> window_values(Window window, std::size_t length, bool periodic = true);

// ------------------------------------------------------ amplitude spectrum --

/// One-sided amplitude spectrum of a finite record (see amplitude_spectrum).
struct AmplitudeSpectrum {
  std::vector<double> frequency;   ///< [Hz] f_k = k·fs/N, k = 0 … ⌊N/2⌋
  std::vector<Complex> amplitude;  ///< [unit] complex peak amplitude c_k (cosine convention)
  std::vector<double> magnitude;   ///< [unit] |c_k|: a sinusoid of amplitude A on bin k shows A
  std::vector<double> phase;       ///< [rad] arg c_k ∈ (−π, π]: x = A cos(2πf t + φ) on a bin shows φ
  double resolution = 0;           ///< [Hz] bin spacing Δf = fs/N
};

/// Scaled DFT of x (N = x.size() ≥ 1) with an optional data window w
/// (periodic, length N):
///     c_k = g_k · Σ_n w_n x_n e^{−2πi kn/N} / Σ_n w_n,
///     g_k = 1 for k = 0 and (N even) k = N/2, g_k = 2 otherwise.
/// A sinusoid A cos(2π f_k t + φ) whose frequency is a bin frequency
/// (integer number of periods in the record) gives c_k = A e^{iφ} exactly,
/// for 0 < k < N/2 with the rectangular, hann and hamming windows and for
/// 2 ≤ k ≤ (N−3)/2 with blackman (the DFT W_m of a periodic cosine window is
/// real and vanishes for |m| > J, J = 1 or 2, so the negative-frequency image
/// does not reach bin k). c_0 is the (window-weighted) mean of x. With the rectangular window the record is
/// reconstructed exactly by x_n = Σ_k Re(c_k e^{2πi kn/N}) and Parseval reads
///     (1/N) Σ_n x_n² = |c_0|² + Σ_{0<k<N/2} |c_k|²/2 + |c_{N/2}|² (N even).
/// Off-bin sinusoids leak (scalloping loss up to 3.9 dB rectangular, 1.4 dB
/// hann). The phase of bins with negligible magnitude is rounding noise.
/// @throws InputError if x is empty or fs is not finite and > 0.
AmplitudeSpectrum amplitude_spectrum(std::span<const double> x, double fs, Window window = Window::rectangular);

/// One-sided mean-square (power) spectrum of the whole record, rectangular
/// window, no detrending [unit²]:
///     P_k = g_k |X_k|² / N²,  g_k as above,  Σ_k P_k = (1/N) Σ_n x_n² exactly.
/// A sinusoid of amplitude A on bin k shows P_k = A²/2 (its mean square).
/// Bin frequencies are k·fs/N as in AmplitudeSpectrum.
/// @throws InputError if x is empty.
std::vector<double> power_spectrum(std::span<const double> x);

// ------------------------------------------------------------- Welch PSD --

/// Removal of a trend from each Welch segment before windowing
/// (scipy.signal.welch's `detrend`).
enum class Detrend {
  none,    ///< "none" (scipy detrend=False)
  mean,    ///< "mean" or "constant": subtract the segment mean
  linear,  ///< "linear": subtract the least-squares straight line of the segment
};

/// "none", "mean" or "linear".
std::string_view to_string(Detrend detrend);

/// "none", "mean", "constant" (= mean, scipy's name) or "linear".
/// @throws InputError listing the valid names.
Detrend parse_detrend(std::string_view name);

/// Normalisation of a Welch estimate.
enum class PsdScaling {
  density,   ///< "density": PSD [unit²/Hz], ∫ PSD df = variance (white noise σ²: PSD = 2σ²/fs)
  spectrum,  ///< "spectrum": power spectrum [unit²], a sinusoid of amplitude A on a bin shows A²/2
};

/// "density" or "spectrum".
std::string_view to_string(PsdScaling scaling);

/// @throws InputError listing the valid names.
PsdScaling parse_psd_scaling(std::string_view name);

/// Parameters of welch_psd. Defaults are scipy.signal.welch's, except the
/// segment length, which has no good default and must be chosen (L = 256 here
/// as in scipy).
struct WelchOptions {
  Window window = Window::hann;      ///< periodic window of length segment_length
  std::size_t segment_length = 256;  ///< L [samples], 2 ≤ L ≤ N (scipy nperseg)
  double overlap_fraction = 0.5;     ///< overlap as a fraction of L, [0, 1); ignored if overlap_samples is set
  std::optional<std::size_t> overlap_samples;  ///< overlap [samples], < L (scipy noverlap)
  std::optional<std::size_t> fft_length;       ///< N_fft ≥ L, zero padding (scipy nfft); default L
  Detrend detrend = Detrend::mean;             ///< per segment, before the window
  PsdScaling scaling = PsdScaling::density;
};

/// Result of welch_psd.
struct Psd {
  std::vector<double> frequency;  ///< [Hz] f_k = k·fs/N_fft, k = 0 … ⌊N_fft/2⌋
  std::vector<double> value;      ///< [unit²/Hz] (density) or [unit²] (spectrum)
  PsdScaling scaling = PsdScaling::density;
  std::size_t segments = 0;  ///< K, number of averaged segments
  std::size_t overlap = 0;   ///< [samples] overlap actually used
  double resolution = 0;     ///< [Hz] bin spacing fs/N_fft
  double enbw = 0;           ///< [Hz] equivalent noise bandwidth fs·Σw²/(Σw)²
};

/// Welch's averaged, modified periodogram (P. D. Welch, IEEE Trans. Audio
/// Electroacoust. 15 (1967) 70–73), one-sided, identical to
///     scipy.signal.welch(x, fs, window, nperseg=L, noverlap=D, nfft=N_fft,
///                        detrend, return_onesided=True, scaling, average='mean').
/// Segments s = 0 … K−1 start at s·(L − D), K = ⌊(N − D)/(L − D)⌋ (trailing
/// samples that do not fill a segment are unused). D = overlap_samples, or
/// ⌊overlap_fraction·L⌋ (rounding-tolerant). For each segment: detrend,
/// multiply by w, zero-pad to N_fft, X_k = DFT. Then
///     P_k = g_k · (1/K) Σ_s |X_k^{(s)}|² · S,
///     S = 1/(fs Σw²) (density) or 1/(Σw)² (spectrum),
///     g_k = 2 except k = 0 and (N_fft even) k = N_fft/2, where g_k = 1.
/// With density scaling Σ_k P_k Δf equals the mean over segments of
/// Σ(w x)²/Σw², i.e. the variance of a stationary mean-removed signal.
/// Detrending biases the lowest bins (white noise, hann, Detrend::mean:
/// E[P_0] = (1/6)·2σ²/fs, E[P_1] = (5/6)·2σ²/fs).
/// Cost O(N log L); memory O(L + N_fft).
/// @throws InputError if fs is not finite and > 0, L < 2, L > N,
///         the overlap is ≥ L (or the fraction outside [0, 1)), or N_fft < L.
Psd welch_psd(std::span<const double> x, double fs, const WelchOptions& options = {});

/// ∫_{f_lo}^{f_hi} S(f) df of a sampled spectral density S(f_i) by the
/// trapezoidal rule on the piecewise-linear interpolant, the band edges being
/// interpolated linearly between their neighbouring samples [unit²].
/// Note: over the full range of a Welch PSD this halves the DC and Nyquist
/// bins, so it differs from the Parseval sum Σ P_k Δf by (P_0 + P_last)Δf/2.
/// @throws InputError if the sizes differ or are < 2, frequency is
///         not strictly increasing, or [f_lo, f_hi] (f_lo ≤ f_hi) is not inside
///         [frequency.front(), frequency.back()].
double integrate_psd(std::span<const double> frequency, std::span<const double> density, double f_lo, double f_hi);

}  // namespace raildyn::analysis

namespace raildyn {

/// Names of the windows, detrends and scalings (to_string / parse_*), in the
/// order the messages list them; "constant" is scipy's alias of "mean".
template <>
struct EnumNames<analysis::Window> {
  static constexpr std::array<NamedValue<analysis::Window>, 4> table{{{analysis::Window::rectangular, "rectangular"},
                                                                      {analysis::Window::hann, "hann"},
                                                                      {analysis::Window::hamming, "hamming"},
                                                                      {analysis::Window::blackman, "blackman"}}};
};
template <>
struct EnumNames<analysis::Detrend> {
  static constexpr std::array<NamedValue<analysis::Detrend>, 4> table{{{analysis::Detrend::none, "none"},
                                                                       {analysis::Detrend::mean, "mean"},
                                                                       {analysis::Detrend::mean, "constant"},
                                                                       {analysis::Detrend::linear, "linear"}}};
};
template <>
struct EnumNames<analysis::PsdScaling> {
  static constexpr std::array<NamedValue<analysis::PsdScaling>, 2> table{
      {{analysis::PsdScaling::density, "density"}, {analysis::PsdScaling::spectrum, "spectrum"}}};
};

}  // namespace raildyn
