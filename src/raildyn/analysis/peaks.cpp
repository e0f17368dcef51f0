#include "raildyn/analysis/peaks.hpp"
#include "raildyn/core/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace raildyn::analysis {

std::vector<CurvePeak> find_peaks(std::span<const double> y, double min_prominence) {
  if (!(min_prominence >= 0))
    throw InputError(fmt::format("find_peaks: min_prominence = {} must be >= 0", min_prominence));
  for (std::size_t i = 0; i < y.size(); ++i)
    if (std::isnan(y[i])) throw InputError(fmt::format("find_peaks: y[{}] is NaN", i));
  std::vector<CurvePeak> out;
  const std::size_t n = y.size();
  std::size_t i = 1;
  while (i + 1 < n) {
    if (!(y[i - 1] < y[i])) {
      ++i;
      continue;
    }
    std::size_t j = i;  // end of a run of equal values
    while (j + 1 < n && y[j + 1] == y[i]) ++j;
    if (j + 1 >= n || !(y[j + 1] < y[i])) {  // reaches the end or rises again: no maximum
      i = j + 1;
      continue;
    }
    const std::size_t p = i + (j - i) / 2;
    double left = y[i];
    for (std::size_t k = i; k-- > 0 && !(y[k] > y[i]);) left = std::min(left, y[k]);
    double right = y[i];
    for (std::size_t k = j + 1; k < n && !(y[k] > y[i]); ++k) right = std::min(right, y[k]);
    const double prominence = y[i] - std::max(left, right);
    if (prominence >= min_prominence) out.push_back({p, y[p], prominence});
    i = j + 1;
  }
  return out;
}

Vertex parabola_vertex(double x0, double y0, double x1, double y1, double x2, double y2) {
  // Newton form p(x) = y0 + d01 (x − x0) + a (x − x0)(x − x1); p'(x) = d01 + a (2x − x0 − x1) = 0.
  const double d01 = (y1 - y0) / (x1 - x0), d12 = (y2 - y1) / (x2 - x1);
  const double a = (d12 - d01) / (x2 - x0);  // second divided difference
  if (!(a != 0) || !std::isfinite(a)) return {x1, y1};
  const double xv = 0.5 * (x0 + x1) - d01 / (2 * a);
  const double yv = y0 + d01 * (xv - x0) + a * (xv - x0) * (xv - x1);
  return {xv, yv};
}

std::vector<SpectrumExtremum> spectrum_extremes(std::span<const double> f, std::span<const double> level_dB,
                                                bool logarithmic, double min_prominence_dB, int sign) {
  std::vector<double> y(level_dB.size());
  for (std::size_t i = 0; i < level_dB.size(); ++i) y[i] = sign * level_dB[i];
  std::vector<SpectrumExtremum> list;
  for (const CurvePeak& p : find_peaks(y, min_prominence_dB)) {
    const std::size_t i = p.index;
    auto x = [&](std::size_t k) { return logarithmic ? std::log(f[k]) : f[k]; };
    const Vertex v = parabola_vertex(x(i - 1), y[i - 1], x(i), y[i], x(i + 1), y[i + 1]);
    SpectrumExtremum e;
    e.index = i;
    e.f = logarithmic ? std::exp(v.x) : v.x;
    e.magnitude = std::pow(10.0, sign * v.y / 20);
    e.prominence_dB = p.prominence;
    e.f_grid = f[i];
    e.grid_magnitude = std::pow(10.0, level_dB[i] / 20);
    list.push_back(e);
  }
  return list;
}

double decibel(double m) { return m > 0 ? std::max(20 * std::log10(m), -400.0) : -400.0; }

}  // namespace raildyn::analysis
