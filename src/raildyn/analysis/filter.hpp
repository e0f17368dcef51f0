#pragma once
/// @file
/// Digital Butterworth filters as cascaded second-order sections (SOS), and
/// causal / zero-phase filtering with them. Designed to reproduce SciPy
/// (scipy.signal.butter(..., output='sos'), sosfilt, sosfiltfilt, sosfreqz of
/// SciPy 1.10) to round-off; see docs/analysis.md §3.
///
/// Section k has the transfer function
///     H_k(z) = (b0 + b1 z⁻¹ + b2 z⁻²) / (a0 + a1 z⁻¹ + a2 z⁻²),  a0 = 1,
/// stored as [b0 b1 b2 a0 a1 a2]; the cascade is H(z) = Π_k H_k(z), z = e^{2πi f/fs}.
/// A first-order factor is a section with b2 = a2 = 0 (or whatever SciPy's
/// pole–zero pairing produces: the same pairing, section order and gain
/// placement — all gain in the first section — are used here).
///
/// Design (Butterworth, order N ≥ 1): analog prototype poles
/// s_m = −exp(iπ m / 2N), m = −N+1, −N+3, …, N−1; analog edge frequencies
/// pre-warped, Ω = 4 tan(π f / fs) (SciPy's normalisation, fs → 2); low-pass
/// s → s/Ω, high-pass s → Ω/s, band-pass s → (s² + Ω1Ω2)/(s(Ω2 − Ω1));
/// bilinear transform z = (4 + s)/(4 − s). Hence |H(fc)| = 1/√2 (−3.0103 dB)
/// exactly at the requested (digital) cut-off frequencies.
///
/// Band-pass of order N has N poles per edge, 2N poles in all, like
/// scipy.signal.butter(N, [f1, f2], 'bandpass'); its skirts fall at 20·N dB/decade.
///
/// Units: frequencies in Hz, the sampling rate fs in Hz (samples per second).
/// All functions throw InputError on bad arguments, naming the
/// argument, its value and the valid range.

#include <array>
#include <complex>
#include <span>
#include <vector>

namespace raildyn::analysis {

/// A cascade of second-order sections [b0 b1 b2 a0 a1 a2] with a0 = 1 (dimensionless coefficients).
struct Sos {
  std::vector<std::array<double, 6>> sections;
};

/// Low-pass Butterworth of order N ≥ 1, cut-off fc [Hz] in (0, fs/2), sampling rate fs [Hz] > 0.
Sos butterworth_lowpass(int order, double fc, double fs);

/// High-pass Butterworth of order N ≥ 1, cut-off fc [Hz] in (0, fs/2), sampling rate fs [Hz] > 0.
Sos butterworth_highpass(int order, double fc, double fs);

/// Band-pass Butterworth with N poles per edge (2N in all, as SciPy), edges 0 < f1 < f2 < fs/2 [Hz].
Sos butterworth_bandpass(int order, double f1, double f2, double fs);

/// Complex frequency response H(e^{2πi f/fs}) of the cascade at f [Hz] (any real f; fs > 0).
std::complex<double> frequency_response(const Sos& sos, double f, double fs);

/// Causal filtering, direct form II transposed, zero initial state (scipy.signal.sosfilt).
/// y has the size of x; x may be empty. Throws if sos has no section or a0 ≠ 1.
std::vector<double> sosfilt(const Sos& sos, std::span<const double> x);

/// Causal filtering from the given initial state zi (one [z0, z1] per section, the
/// DF-II-transposed delay registers, as scipy.signal.sosfilt(sos, x, zi=zi)).
/// Throws if zi.size() ≠ number of sections.
std::vector<double> sosfilt(const Sos& sos, std::span<const double> x, std::span<const std::array<double, 2>> zi);

/// Steady-state initial state of the cascade for a unit-step input
/// (scipy.signal.sosfilt_zi); multiply by x[0] to start without a transient.
std::vector<std::array<double, 2>> sosfilt_zi(const Sos& sos);

/// Number of samples by which sosfiltfilt extends each end of the signal:
/// 3·(2·S + 1 − min(#sections with b2 = 0, #sections with a2 = 0)), S = number of sections
/// (SciPy's default padlen).
std::size_t sosfiltfilt_padlen(const Sos& sos);

/// Zero-phase forward–backward filtering as scipy.signal.sosfiltfilt with its defaults:
/// odd extension of length sosfiltfilt_padlen(sos) at both ends (2x₀ − x_{k}, 2x_{n−1} − x_{n−1−k}),
/// forward pass from the state sosfilt_zi·(first padded sample), backward pass from
/// sosfilt_zi·(last forward output), extension removed. The magnitude response is |H|²
/// (−6.02 dB at a Butterworth cut-off) and the phase is zero.
/// Throws if x.size() ≤ padlen.
std::vector<double> sosfiltfilt(const Sos& sos, std::span<const double> x);

// --- Seed-002 Fig. 13: maxima of the low-pass-filtered signal vs cut-off ------------------

/// Options of lowpass_extrema.
struct LowpassExtremaOptions {
  int order = 4;           ///< Butterworth order N (seed 002 uses a fourth-order filter) [-]
  bool zero_phase = true;  ///< true: sosfiltfilt (no delay, magnitude |H|²); false: causal
                           ///< sosfilt started from the steady state at x[0] (no start-up transient)
  double t0 = 0.0;         ///< time of sample 0 [s], for the reported times
  /// The extremes are taken over samples [first, end) only; the samples before
  /// are a lead-in that moves the filter's start-up edge (the 15-sample odd
  /// padding of sosfiltfilt) out of the analysed part. Must be < the length.
  std::size_t first = 0;
};

/// Extremes of the low-pass-filtered signal for one cut-off frequency.
struct LowpassExtremum {
  double cutoff_Hz;  ///< cut-off frequency fc [Hz]
  double max;        ///< maximum of the filtered signal [unit of x]
  double t_max;      ///< time of the maximum [s] (first occurrence)
  double min;        ///< minimum of the filtered signal [unit of x]
  double t_min;      ///< time of the minimum [s] (first occurrence)
};

/// For each cut-off fc (each in (0, fs/2) [Hz]) low-pass-filter x with a Butterworth
/// filter of options.order and return the maximum and minimum of the filtered signal
/// (seed 002, Nielsen 2008, Fig. 13: "maximum of vertical wheel–rail contact force,
/// influence of low-pass filtering with different cut-off frequencies").
/// Results are in the order of `cutoffs_Hz`. Throws on an empty or non-finite x, a bad
/// cut-off, order < 1, fs ≤ 0, or (zero-phase) a signal not longer than the padding.
std::vector<LowpassExtremum> lowpass_extrema(std::span<const double> x, double fs, std::span<const double> cutoffs_Hz,
                                             const LowpassExtremaOptions& options = {});

}  // namespace raildyn::analysis
