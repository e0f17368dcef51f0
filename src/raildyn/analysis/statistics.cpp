#include "raildyn/analysis/statistics.hpp"
#include "raildyn/core/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace raildyn::analysis {

namespace {

void check_not_empty(const char* fn, std::span<const double> x) {
  if (x.empty()) throw InputError(fmt::format("{}: signal is empty (need >= 1 sample)", fn));
}

void check_no_nan(const char* fn, std::span<const double> x) {
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::isnan(x[i])) throw InputError(fmt::format("{}: x[{}] is NaN", fn, i));
}

void check_rate(const char* fn, double fs) {
  if (!(std::isfinite(fs) && fs > 0))
    throw InputError(fmt::format("{}: sample rate fs = {} must be finite and > 0 [Hz]", fn, fs));
}

/// Percentile of already sorted, non-empty, NaN-free values (numpy 'linear').
double sorted_percentile(const std::vector<double>& a, double q) {
  const double h = static_cast<double>(a.size() - 1) * (q / 100.0);
  const std::size_t j = static_cast<std::size_t>(std::floor(h));
  if (j + 1 >= a.size()) return a.back();
  const double g = h - static_cast<double>(j);
  // numpy's _lerp: a + (b − a)g, evaluated from the nearer end for g ≥ 0.5.
  const double lo = a[j], hi = a[j + 1];
  return g >= 0.5 ? hi - (hi - lo) * (1.0 - g) : lo + (hi - lo) * g;
}

void check_q(const char* fn, double q) {
  if (!(q >= 0 && q <= 100)) throw InputError(fmt::format("{}: q = {} must be in [0, 100]", fn, q));
}

struct WindowGeometry {
  std::size_t length, hop, count;
};

WindowGeometry window_geometry(const char* fn, std::size_t n, double fs, const RunningWindow& w) {
  check_rate(fn, fs);
  if (!(std::isfinite(w.duration) && w.duration > 0))
    throw InputError(fmt::format("{}: window duration {} s must be finite and > 0", fn, w.duration));
  if (!(std::isfinite(w.hop) && w.hop > 0))
    throw InputError(fmt::format("{}: hop {} s must be finite and > 0", fn, w.hop));
  if (!std::isfinite(w.start_time))
    throw InputError(fmt::format("{}: start time {} s must be finite", fn, w.start_time));
  const double l = std::round(w.duration * fs), h = std::round(w.hop * fs);
  if (l < 1)
    throw InputError(fmt::format("{}: window duration {} s is {} samples at fs = {} Hz; must be >= 1 sample", fn,
                                 w.duration, l, fs));
  if (h < 1)
    throw InputError(fmt::format("{}: hop {} s is {} samples at fs = {} Hz; must be >= 1 sample", fn, w.hop, h, fs));
  if (l > static_cast<double>(n))
    throw InputError(fmt::format("{}: window duration {} s = {} samples exceeds the signal length {} samples", fn,
                                 w.duration, l, n));
  const auto len = static_cast<std::size_t>(l), hop = static_cast<std::size_t>(h);
  return {len, hop, 1 + (n - len) / hop};
}

/// Aggregate `op` (associative, e.g. sum or max) of v over windows
/// [jH, jH + L) without subtraction: blocks of L samples; a window starting
/// at offset r in block b is suffix_b(r) ⊕ prefix_{b+1}(r − 1)
/// (M. van Herk, Pattern Recogn. Lett. 13 (1992) 517–521; J. Gil and
/// M. Werman, IEEE PAMI 15 (1993) 504–507).
template <class Value, class Op>
std::vector<double> sliding(std::size_t n, const WindowGeometry& g, Value value, Op op) {
  const std::size_t len = g.length;
  std::vector<double> out(g.count), suffix(len), prefix(len);
  std::size_t block = static_cast<std::size_t>(-1);
  for (std::size_t j = 0; j < g.count; ++j) {
    const std::size_t a = j * g.hop;
    const std::size_t b = a / len, r = a % len;
    if (b != block) {
      block = b;
      const std::size_t s0 = b * len, s1 = std::min(n, s0 + len);  // block b: [s0, s1)
      for (std::size_t i = s1 - s0; i-- > 0;)
        suffix[i] = (i + 1 == s1 - s0) ? value(s0 + i) : op(value(s0 + i), suffix[i + 1]);
      const std::size_t p1 = std::min(n, s1 + len);  // block b+1: [s1, p1)
      for (std::size_t i = 0; s1 + i < p1; ++i) prefix[i] = i == 0 ? value(s1) : op(prefix[i - 1], value(s1 + i));
    }
    out[j] = r == 0 ? suffix[0] : op(suffix[r], prefix[r - 1]);
  }
  return out;
}

WindowedSeries series(const WindowGeometry& g, double fs, double t0, std::vector<double> values) {
  WindowedSeries s;
  s.window_samples = g.length;
  s.hop_samples = g.hop;
  s.value = std::move(values);
  s.time.resize(g.count);
  const double half = 0.5 * static_cast<double>(g.length - 1);
  for (std::size_t j = 0; j < g.count; ++j) s.time[j] = t0 + (static_cast<double>(j * g.hop) + half) / fs;
  return s;
}

}  // namespace

double mean(std::span<const double> x) {
  check_not_empty("mean", x);
  double s = 0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

double rms(std::span<const double> x) {
  check_not_empty("rms", x);
  double s = 0;
  for (double v : x) s += v * v;
  return std::sqrt(s / static_cast<double>(x.size()));
}

double peak(std::span<const double> x) {
  check_not_empty("peak", x);
  check_no_nan("peak", x);
  double p = 0;
  for (double v : x) p = std::max(p, std::abs(v));
  return p;
}

Extremes extremes(std::span<const double> x, double fs, double t0) {
  check_not_empty("extremes", x);
  check_no_nan("extremes", x);
  check_rate("extremes", fs);
  std::size_t imax = 0, imin = 0, iabs = 0;
  for (std::size_t i = 1; i < x.size(); ++i) {
    if (x[i] > x[imax]) imax = i;
    if (x[i] < x[imin]) imin = i;
    if (std::abs(x[i]) > std::abs(x[iabs])) iabs = i;
  }
  auto at = [&](std::size_t i, double v) { return Extreme{v, i, t0 + static_cast<double>(i) / fs}; };
  return {at(imax, x[imax]), at(imin, x[imin]), at(iabs, std::abs(x[iabs]))};
}

double percentile(std::span<const double> x, double q) {
  check_not_empty("percentile", x);
  check_q("percentile", q);
  check_no_nan("percentile", x);
  std::vector<double> a(x.begin(), x.end());
  std::sort(a.begin(), a.end());
  return sorted_percentile(a, q);
}

std::vector<double> percentiles(std::span<const double> x, std::span<const double> q) {
  check_not_empty("percentiles", x);
  for (double v : q) check_q("percentiles", v);
  check_no_nan("percentiles", x);
  std::vector<double> a(x.begin(), x.end());
  std::sort(a.begin(), a.end());
  std::vector<double> p;
  p.reserve(q.size());
  for (double v : q) p.push_back(sorted_percentile(a, v));
  return p;
}

WindowedSeries windowed_rms(std::span<const double> x, double fs, const RunningWindow& window) {
  const WindowGeometry g = window_geometry("windowed_rms", x.size(), fs, window);
  std::vector<double> v = sliding(
      x.size(), g, [&](std::size_t i) { return x[i] * x[i]; }, [](double a, double b) { return a + b; });
  for (double& s : v) s = std::sqrt(s / static_cast<double>(g.length));
  return series(g, fs, window.start_time, std::move(v));
}

WindowedSeries windowed_peak(std::span<const double> x, double fs, const RunningWindow& window) {
  const WindowGeometry g = window_geometry("windowed_peak", x.size(), fs, window);
  check_no_nan("windowed_peak", x);
  std::vector<double> v = sliding(
      x.size(), g, [&](std::size_t i) { return std::abs(x[i]); }, [](double a, double b) { return std::max(a, b); });
  return series(g, fs, window.start_time, std::move(v));
}

}  // namespace raildyn::analysis
