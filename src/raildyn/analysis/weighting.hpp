#pragma once
/// @file
/// Frequency weightings of sound levels (IEC 61672-1:2013 §5.5 and Annex E).
/// Theory and sources: docs/theory.md §14.1.
///
/// A weighting, the closed form of IEC 61672-1 Annex E (E.6):
///     R_A(f) = f4² f⁴ / [ (f² + f1²) · √((f² + f2²)(f² + f3²)) · (f² + f4²) ]
///     A(f)   = 20·log10( R_A(f) / R_A(1000 Hz) )  [dB]
/// with the pole frequencies f1 = 20.598997 Hz, f2 = 107.65265 Hz,
/// f3 = 737.86223 Hz, f4 = 12194.217 Hz, so A(1000 Hz) = 0 exactly
/// (IEC writes the normalisation as the constant A1000 = −2.000 dB).
/// An A-weighted band level is L_A = L + A(f_m) at the band's exact mid-band
/// frequency f_m (IEC 61672-1 Table 3 lists A at the base-10 f_m, rounded to 0.1 dB).

#include <string_view>

namespace raildyn::analysis {

/// How a spectrum is weighted before totals are formed.
enum class Weighting {
  A,  ///< "A": IEC 61672-1 A weighting
  Z,  ///< "Z": zero (flat) weighting, 0 dB at every frequency
};

/// "A" or "Z".
std::string_view to_string(Weighting w);

/// @throws InputError listing the valid names ("A", "Z").
Weighting parse_weighting(std::string_view name);

/// A(f) [dB] of the formula above. @throws InputError unless f is finite and > 0 [Hz].
double a_weighting_dB(double f);

/// The weighting in dB at f [Hz]: a_weighting_dB(f) for A, 0 for Z.
/// @throws InputError unless f is finite and > 0.
double weighting_dB(Weighting w, double f);

}  // namespace raildyn::analysis
