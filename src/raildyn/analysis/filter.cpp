#include "raildyn/analysis/filter.hpp"
#include "raildyn/core/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace raildyn::analysis {

namespace {

using cd = std::complex<double>;

/// Zeros, poles and gain of a transfer function (analog or digital).
struct Zpk {
  std::vector<cd> z;
  std::vector<cd> p;
  double k = 1.0;
};

void check_order(const char* who, int order) {
  if (order < 1) throw InputError(fmt::format("{}: order {} must be >= 1", who, order));
}

void check_fs(const char* who, double fs) {
  if (!(std::isfinite(fs) && fs > 0))
    throw InputError(fmt::format("{}: sampling rate fs = {} Hz must be finite and > 0", who, fs));
}

void check_edge(const char* who, const char* what, double f, double fs) {
  if (!(std::isfinite(f) && f > 0 && f < fs / 2))
    throw InputError(fmt::format("{}: {} {} Hz must be in (0, fs/2 = {} Hz)", who, what, f, fs / 2));
}

void check_sos(const char* who, const Sos& sos) {
  if (sos.sections.empty()) throw InputError(fmt::format("{}: sos has no section", who));
  for (std::size_t s = 0; s < sos.sections.size(); ++s)
    if (sos.sections[s][3] != 1.0)
      throw InputError(fmt::format("{}: section {} has a0 = {}, expected 1", who, s, sos.sections[s][3]));
}

/// Analog Butterworth prototype (scipy.signal.buttap): unit cut-off, no zeros, k = 1.
Zpk buttap(int n) {
  Zpk r;
  for (int m = -n + 1; m < n; m += 2) {
    const double theta = std::numbers::pi * m / (2.0 * n);
    r.p.emplace_back(-std::cos(theta), -std::sin(theta));
  }
  return r;
}

/// SciPy's normalisation: digital frequencies in units of the Nyquist frequency, fs → 2,
/// then Ω = 2·2·tan(π·Wn/2).
double prewarp(double f, double fs) {
  const double wn = 2 * f / fs;
  return 2 * 2.0 * std::tan(std::numbers::pi * wn / 2.0);
}

Zpk lp2lp(Zpk a, double wo) {
  const int degree = static_cast<int>(a.p.size()) - static_cast<int>(a.z.size());
  for (auto& z : a.z) z *= wo;
  for (auto& p : a.p) p *= wo;
  a.k *= std::pow(wo, degree);
  return a;
}

Zpk lp2hp(Zpk a, double wo) {
  const std::size_t degree = a.p.size() - a.z.size();
  cd num = 1.0, den = 1.0;
  for (auto& z : a.z) num *= -z;
  for (auto& p : a.p) den *= -p;
  for (auto& z : a.z) z = wo / z;
  for (auto& p : a.p) p = wo / p;
  a.z.insert(a.z.end(), degree, cd(0.0));
  a.k *= (num / den).real();
  return a;
}

Zpk lp2bp(const Zpk& a, double wo, double bw) {
  const std::size_t degree = a.p.size() - a.z.size();
  Zpk r;
  auto transform = [&](const std::vector<cd>& in, std::vector<cd>& out) {
    std::vector<cd> lp(in.size());
    for (std::size_t i = 0; i < in.size(); ++i) lp[i] = in[i] * bw / 2.0;
    for (const auto& v : lp) out.push_back(v + std::sqrt(v * v - wo * wo));
    for (const auto& v : lp) out.push_back(v - std::sqrt(v * v - wo * wo));
  };
  transform(a.z, r.z);
  transform(a.p, r.p);
  r.z.insert(r.z.end(), degree, cd(0.0));
  r.k = a.k * std::pow(bw, static_cast<double>(degree));
  return r;
}

/// Bilinear transform with fs = 2 (z = (4 + s)/(4 − s)); zeros at infinity go to z = −1.
Zpk bilinear(const Zpk& a) {
  const double fs2 = 4.0;
  const std::size_t degree = a.p.size() - a.z.size();
  Zpk r;
  cd num = 1.0, den = 1.0;
  for (const auto& z : a.z) {
    r.z.push_back((fs2 + z) / (fs2 - z));
    num *= fs2 - z;
  }
  for (const auto& p : a.p) {
    r.p.push_back((fs2 + p) / (fs2 - p));
    den *= fs2 - p;
  }
  r.z.insert(r.z.end(), degree, cd(-1.0));
  r.k = a.k * (num / den).real();
  return r;
}

bool is_real(const cd& v) { return v.imag() == 0.0; }

/// scipy.signal._filter_design._cplxreal: one member (positive imaginary part, averaged with
/// the conjugate of its partner) of each complex pair sorted by real part then |imag|,
/// followed by the real values sorted by real part; all returned with an exactly zero or
/// positive imaginary part.
std::vector<cd> cplxreal(std::vector<cd> v) {
  const double tol = 100 * std::numeric_limits<double>::epsilon();
  std::stable_sort(v.begin(), v.end(), [](const cd& a, const cd& b) {
    if (a.real() != b.real()) return a.real() < b.real();
    return std::abs(a.imag()) < std::abs(b.imag());
  });
  std::vector<cd> real, pos, neg;
  for (const auto& x : v) {
    if (std::abs(x.imag()) <= tol * std::abs(x))
      real.emplace_back(x.real(), 0.0);
    else if (x.imag() > 0)
      pos.push_back(x);
    else
      neg.push_back(x);
  }
  if (pos.size() != neg.size()) throw std::logic_error("butterworth: complex pole or zero without its conjugate");
  std::vector<cd> out;
  for (std::size_t i = 0; i < pos.size(); ++i) {
    if (std::abs(pos[i] - std::conj(neg[i])) > tol * std::abs(neg[i]))
      throw std::logic_error("butterworth: complex pole or zero without its conjugate");
    out.push_back((pos[i] + std::conj(neg[i])) / 2.0);
  }
  out.insert(out.end(), real.begin(), real.end());
  return out;
}

/// Index of the "worst" digital pole: the one closest to the unit circle (first on ties).
std::size_t idx_worst(const std::vector<cd>& p) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < p.size(); ++i)
    if (std::abs(1 - std::abs(p[i])) < std::abs(1 - std::abs(p[best]))) best = i;
  return best;
}

enum class Which { any, real, complex };

/// Index of the value in `from` nearest to `to` among those of the requested kind.
std::size_t nearest(const std::vector<cd>& from, cd to, Which which) {
  std::size_t best = from.size();
  for (std::size_t i = 0; i < from.size(); ++i) {
    if (which == Which::real && !is_real(from[i])) continue;
    if (which == Which::complex && is_real(from[i])) continue;
    if (best == from.size() || std::abs(from[i] - to) < std::abs(from[best] - to)) best = i;
  }
  if (best == from.size()) throw std::logic_error("butterworth: no zero of the requested kind left");
  return best;
}

cd take(std::vector<cd>& v, std::size_t i) {
  const cd x = v[i];
  v.erase(v.begin() + static_cast<std::ptrdiff_t>(i));
  return x;
}

/// Coefficients of Π(1 − r_j x) for up to two roots, written right-aligned into three
/// slots (as scipy's _single_zpksos); a complex root stands for itself and its conjugate.
void fill_poly(const std::vector<cd>& roots, double* c) {
  c[0] = c[1] = c[2] = 0.0;
  std::vector<double> poly;
  if (roots.empty()) {
    poly = {1.0};
  } else if (roots.size() == 1) {
    poly = {1.0, -roots[0].real()};
  } else {
    const cd r1 = roots[0], r2 = roots[1];
    poly = {1.0, (-r2 + -r1).real(), (r1 * r2).real()};
  }
  const std::size_t off = 3 - poly.size();
  for (std::size_t i = 0; i < poly.size(); ++i) c[off + i] = poly[i];
}

std::array<double, 6> single_section(const std::vector<cd>& z, const std::vector<cd>& p) {
  std::array<double, 6> s{};
  fill_poly(z, s.data());
  fill_poly(p, s.data() + 3);
  return s;
}

std::size_t count_real(const std::vector<cd>& v) {
  return static_cast<std::size_t>(std::count_if(v.begin(), v.end(), is_real));
}

/// Port of scipy.signal.zpk2sos(z, p, k) for digital filters with pairing='nearest'
/// (SciPy 1.10): sections ordered so that the poles closest to the unit circle come last,
/// each pole pair matched with the nearest zeros, the gain put into the first section.
Sos zpk2sos(Zpk a) {
  auto& z = a.z;
  auto& p = a.p;
  if (z.size() < p.size()) z.insert(z.end(), p.size() - z.size(), cd(0.0));
  if (p.size() < z.size()) p.insert(p.end(), z.size() - p.size(), cd(0.0));
  const std::size_t n_sections = (p.size() + 1) / 2;
  if (p.size() % 2 == 1) {
    p.emplace_back(0.0);
    z.emplace_back(0.0);
  }
  z = cplxreal(z);
  p = cplxreal(p);

  Sos sos;
  sos.sections.resize(n_sections);
  for (std::size_t si = n_sections; si-- > 0;) {
    const cd p1 = take(p, idx_worst(p));
    if (is_real(p1) && count_real(p) == 0) {
      // Special case (1): last remaining real pole, paired with a pole at 0.
      const cd z1 = take(z, nearest(z, p1, Which::real));
      sos.sections[si] = single_section({z1, 0.0}, {p1, 0.0});
    } else if (p.size() + 1 == z.size() && !is_real(p1) && count_real(p) == 1 && count_real(z) == 1) {
      // Special case (2): one real pole and one real zero left; pair with a complex zero.
      const cd z1 = take(z, nearest(z, p1, Which::complex));
      sos.sections[si] = single_section({z1, std::conj(z1)}, {p1, std::conj(p1)});
    } else {
      cd p2;
      if (is_real(p1)) {
        std::vector<std::size_t> real_idx;
        std::vector<cd> real_p;
        for (std::size_t i = 0; i < p.size(); ++i)
          if (is_real(p[i])) {
            real_idx.push_back(i);
            real_p.push_back(p[i]);
          }
        p2 = take(p, real_idx[idx_worst(real_p)]);
      } else {
        p2 = std::conj(p1);
      }
      if (!z.empty()) {
        const cd z1 = take(z, nearest(z, p1, Which::any));
        if (!is_real(z1)) {
          sos.sections[si] = single_section({z1, std::conj(z1)}, {p1, p2});
        } else if (!z.empty()) {
          const cd z2 = take(z, nearest(z, p1, Which::real));
          sos.sections[si] = single_section({z1, z2}, {p1, p2});
        } else {
          sos.sections[si] = single_section({z1}, {p1, p2});
        }
      } else {
        sos.sections[si] = single_section({}, {p1, p2});
      }
    }
  }
  for (int i = 0; i < 3; ++i) sos.sections[0][i] *= a.k;
  return sos;
}

/// One pass of DF-II-transposed filtering in place, state updated (scipy's _sosfilt loop).
void filter_in_place(const Sos& sos, std::vector<double>& x, std::vector<std::array<double, 2>>& zi) {
  const std::size_t ns = sos.sections.size();
  for (double& xn : x) {
    double v = xn;
    for (std::size_t s = 0; s < ns; ++s) {
      const auto& c = sos.sections[s];
      auto& st = zi[s];
      const double in = v;
      v = c[0] * in + st[0];
      st[0] = c[1] * in - c[4] * v + st[1];
      st[1] = c[2] * in - c[5] * v;
    }
    xn = v;
  }
}

}  // namespace

Sos butterworth_lowpass(int order, double fc, double fs) {
  const char* who = "butterworth_lowpass";
  check_order(who, order);
  check_fs(who, fs);
  check_edge(who, "cut-off", fc, fs);
  return zpk2sos(bilinear(lp2lp(buttap(order), prewarp(fc, fs))));
}

Sos butterworth_highpass(int order, double fc, double fs) {
  const char* who = "butterworth_highpass";
  check_order(who, order);
  check_fs(who, fs);
  check_edge(who, "cut-off", fc, fs);
  return zpk2sos(bilinear(lp2hp(buttap(order), prewarp(fc, fs))));
}

Sos butterworth_bandpass(int order, double f1, double f2, double fs) {
  const char* who = "butterworth_bandpass";
  check_order(who, order);
  check_fs(who, fs);
  check_edge(who, "lower edge f1 =", f1, fs);
  check_edge(who, "upper edge f2 =", f2, fs);
  if (!(f1 < f2))
    throw InputError(fmt::format("{}: lower edge f1 = {} Hz must be < upper edge f2 = {} Hz", who, f1, f2));
  const double w1 = prewarp(f1, fs), w2 = prewarp(f2, fs);
  return zpk2sos(bilinear(lp2bp(buttap(order), std::sqrt(w1 * w2), w2 - w1)));
}

std::complex<double> frequency_response(const Sos& sos, double f, double fs) {
  check_sos("frequency_response", sos);
  check_fs("frequency_response", fs);
  if (!std::isfinite(f)) throw InputError(fmt::format("frequency_response: frequency f = {} Hz must be finite", f));
  // w = z⁻¹ = e^{−iω}. Each quadratic c0 + c1 w + c2 w² is evaluated as a Taylor expansion about
  // the nearer of w0 = ±1, c(w0) + c'(w0)(w − w0) + c2 (w − w0)², with w − w0 formed without
  // cancellation: the direct form loses all digits near the zeros at z = ±1 (deep stop bands).
  const double omega = 2 * std::numbers::pi * f / fs;
  const cd w = std::exp(cd(0.0, -omega));
  const double s = std::sin(omega / 2), c = std::cos(omega / 2);
  const bool near_plus_one = w.real() >= 0;
  const double w0 = near_plus_one ? 1.0 : -1.0;
  const cd dw = near_plus_one ? cd(-2 * s * s, -std::sin(omega)) : cd(2 * c * c, -std::sin(omega));
  auto quad = [&](double c0, double c1, double c2) {
    return (c0 + c1 * w0 + c2 * w0 * w0) + (c1 + 2 * c2 * w0) * dw + c2 * dw * dw;
  };
  cd h = 1.0;
  for (const auto& q : sos.sections) h *= quad(q[0], q[1], q[2]) / quad(q[3], q[4], q[5]);
  return h;
}

std::vector<double> sosfilt(const Sos& sos, std::span<const double> x) {
  check_sos("sosfilt", sos);
  std::vector<std::array<double, 2>> zi(sos.sections.size(), {0.0, 0.0});
  std::vector<double> y(x.begin(), x.end());
  filter_in_place(sos, y, zi);
  return y;
}

std::vector<double> sosfilt(const Sos& sos, std::span<const double> x, std::span<const std::array<double, 2>> zi) {
  check_sos("sosfilt", sos);
  if (zi.size() != sos.sections.size())
    throw InputError(
        fmt::format("sosfilt: initial state zi has {} sections, expected {}", zi.size(), sos.sections.size()));
  std::vector<std::array<double, 2>> state(zi.begin(), zi.end());
  std::vector<double> y(x.begin(), x.end());
  filter_in_place(sos, y, state);
  return y;
}

std::vector<std::array<double, 2>> sosfilt_zi(const Sos& sos) {
  check_sos("sosfilt_zi", sos);
  std::vector<std::array<double, 2>> zi;
  double scale = 1.0;
  for (const auto& c : sos.sections) {
    // Steady state of DF-II-T under a unit step: y = G = Σb/Σa, z1 = b2 − a2 G, z0 = b1 − a1 G + z1.
    const double asum = c[3] + c[4] + c[5];
    if (asum == 0.0) throw InputError("sosfilt_zi: a section has a pole at z = 1 (no steady state)");
    const double g = (c[0] + c[1] + c[2]) / asum;
    const double z1 = c[2] - c[5] * g;
    const double z0 = c[1] - c[4] * g + z1;
    zi.push_back({scale * z0, scale * z1});
    scale *= g;
  }
  return zi;
}

std::size_t sosfiltfilt_padlen(const Sos& sos) {
  check_sos("sosfiltfilt_padlen", sos);
  std::size_t nb = 0, na = 0;
  for (const auto& c : sos.sections) {
    nb += c[2] == 0.0;
    na += c[5] == 0.0;
  }
  return 3 * (2 * sos.sections.size() + 1 - std::min(nb, na));
}

std::vector<double> sosfiltfilt(const Sos& sos, std::span<const double> x) {
  const std::size_t edge = sosfiltfilt_padlen(sos);
  const std::size_t n = x.size();
  if (n <= edge)
    throw InputError(fmt::format(
        "sosfiltfilt: signal length {} must be > padlen = {} (3·(2·sections + 1 − first-order sections))", n, edge));
  // Odd extension.
  std::vector<double> ext;
  ext.reserve(n + 2 * edge);
  for (std::size_t i = edge; i >= 1; --i) ext.push_back(2 * x[0] - x[i]);
  ext.insert(ext.end(), x.begin(), x.end());
  for (std::size_t i = 1; i <= edge; ++i) ext.push_back(2 * x[n - 1] - x[n - 1 - i]);

  const auto zi = sosfilt_zi(sos);
  auto state = zi;
  for (auto& s : state) s = {s[0] * ext.front(), s[1] * ext.front()};
  filter_in_place(sos, ext, state);
  std::reverse(ext.begin(), ext.end());
  state = zi;
  for (auto& s : state) s = {s[0] * ext.front(), s[1] * ext.front()};
  filter_in_place(sos, ext, state);
  std::reverse(ext.begin(), ext.end());
  return std::vector<double>(ext.begin() + static_cast<std::ptrdiff_t>(edge),
                             ext.end() - static_cast<std::ptrdiff_t>(edge));
}

std::vector<LowpassExtremum> lowpass_extrema(std::span<const double> x, double fs, std::span<const double> cutoffs_Hz,
                                             const LowpassExtremaOptions& options) {
  const char* who = "lowpass_extrema";
  check_order(who, options.order);
  check_fs(who, fs);
  if (x.empty()) throw InputError("lowpass_extrema: empty signal");
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i])) throw InputError(fmt::format("lowpass_extrema: sample {} = {} is not finite", i, x[i]));
  if (!std::isfinite(options.t0))
    throw InputError(fmt::format("lowpass_extrema: t0 = {} s must be finite", options.t0));
  for (const double fc : cutoffs_Hz) check_edge(who, "cut-off", fc, fs);
  if (options.first >= x.size())
    throw InputError(
        fmt::format("lowpass_extrema: first = {} must be below the signal length {}", options.first, x.size()));

  std::vector<LowpassExtremum> out;
  out.reserve(cutoffs_Hz.size());
  for (const double fc : cutoffs_Hz) {
    const Sos sos = butterworth_lowpass(options.order, fc, fs);
    std::vector<double> y;
    if (options.zero_phase) {
      y = sosfiltfilt(sos, x);
    } else {
      auto zi = sosfilt_zi(sos);
      for (auto& s : zi) s = {s[0] * x[0], s[1] * x[0]};
      y = sosfilt(sos, x, zi);
    }
    const auto from = y.begin() + static_cast<std::ptrdiff_t>(options.first);
    const auto imax = std::max_element(from, y.end());  // first occurrence
    const auto imin = std::min_element(from, y.end());
    const auto i_max = static_cast<double>(imax - y.begin());
    const auto i_min = static_cast<double>(imin - y.begin());
    out.push_back({fc, *imax, options.t0 + i_max / fs, *imin, options.t0 + i_min / fs});
  }
  return out;
}

}  // namespace raildyn::analysis
