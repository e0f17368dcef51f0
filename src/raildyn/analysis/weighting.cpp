#include "raildyn/analysis/weighting.hpp"
#include "raildyn/core/error.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>

namespace raildyn::analysis {

namespace {

/// R_A(f) of IEC 61672-1 (E.6) without the normalisation.
double r_a(double f) {
  constexpr double f1 = 20.598997, f2 = 107.65265, f3 = 737.86223, f4 = 12194.217;
  const double f2s = f * f;
  return f4 * f4 * f2s * f2s / ((f2s + f1 * f1) * std::sqrt((f2s + f2 * f2) * (f2s + f3 * f3)) * (f2s + f4 * f4));
}

void check_frequency(const char* fn, double f) {
  if (!(std::isfinite(f) && f > 0))
    throw InputError(fmt::format("{}: frequency {} must be finite and > 0 [Hz]", fn, f));
}

}  // namespace

std::string_view to_string(Weighting w) { return w == Weighting::A ? "A" : "Z"; }

Weighting parse_weighting(std::string_view name) {
  if (name == "A") return Weighting::A;
  if (name == "Z") return Weighting::Z;
  throw InputError(fmt::format("unknown weighting '{}' (valid: A, Z)", std::string(name)));
}

double a_weighting_dB(double f) {
  check_frequency("a_weighting_dB", f);
  return 20.0 * std::log10(r_a(f) / r_a(1000.0));
}

double weighting_dB(Weighting w, double f) {
  check_frequency("weighting_dB", f);
  return w == Weighting::A ? a_weighting_dB(f) : 0.0;
}

}  // namespace raildyn::analysis
