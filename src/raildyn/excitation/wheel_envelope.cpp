#include "raildyn/excitation/wheel_envelope.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <climits>
#include <cmath>

#include "raildyn/core/error.hpp"

namespace raildyn {

WheelEnvelope::WheelEnvelope(std::shared_ptr<const Irregularity> base, double radius, double half_width, double step,
                             std::vector<RailSurface::Gap> gaps)
    : base_(std::move(base)), gaps_(std::move(gaps)), radius_(radius), half_width_(half_width), step_(step) {
  if (!base_) throw InputError("wheel contact filter: no irregularity to filter");
  if (!(std::isfinite(radius) && radius > 0))
    throw InputError(fmt::format("wheel contact filter: wheel radius {} m must be finite and > 0", radius));
  if (!(half_width > 0 && half_width <= radius))
    throw InputError(fmt::format(
        "wheel contact filter: search half-width {} m must be > 0 and at most the wheel radius {} m (a contact "
        "filter wider than the wheel)",
        half_width, radius));
  if (!(step > 0 && step <= half_width))
    throw InputError(
        fmt::format("wheel contact filter: step {} m must be > 0 and at most the half-width {} m", step, half_width));
  for (const RailSurface::Gap& g : gaps_)
    if (!(std::isfinite(g.from) && std::isfinite(g.to) && g.from < g.to))
      throw InputError(fmt::format("wheel contact filter: gap ({}, {}) m must have from < to", g.from, g.to));
  std::sort(gaps_.begin(), gaps_.end(),
            [](const RailSurface::Gap& a, const RailSurface::Gap& b) { return a.from < b.from; });
  half_steps_ = static_cast<int>(std::floor(half_width / step + 1e-9));
}

double WheelEnvelope::lift(double d) const { return d * d / (radius_ + std::sqrt(radius_ * radius_ - d * d)); }

WheelEnvelope::Contact WheelEnvelope::contact(double x) const {
  // The sample at s = x first: where the wheel touches under its centre the
  // result is r(x) exactly.
  const double r0 = base_->depth(x);
  Contact best{r0, x};
  int kbest = 0;
  for (int k = -half_steps_; k <= half_steps_; ++k) {
    if (k == 0) continue;
    const double d = k * step_;
    const double v = base_->depth(x + d) + lift(d);
    if (v < best.depth) {
      best = {v, x + d};
      kbest = k;
    }
  }
  return refined(x, kbest, best);
}

WheelEnvelope::Contact WheelEnvelope::refined(double x, int kbest, Contact best) const {
  if (kbest == 0 || kbest == -half_steps_ || kbest == half_steps_) return best;
  // Parabola through the best sample and its neighbours (a smooth minimum
  // between grid points); kept only if it lies between them and is lower.
  auto value = [&](int k) { return base_->depth(x + k * step_) + lift(k * step_); };
  const double fm = value(kbest - 1), f0 = best.depth, fp = value(kbest + 1);
  const double curvature = fm - 2 * f0 + fp;
  if (curvature > 0) {
    const double t = 0.5 * (fm - fp) / curvature;  // in (−½, ½) for a grid minimum
    const double d = (kbest + t) * step_;
    const double v = base_->depth(x + d) + lift(d);
    if (std::abs(t) < 1 && v < best.depth) best = {v, x + d};
  }
  return best;
}

std::vector<WheelEnvelope::Contact> WheelEnvelope::pieces(double x) const {
  // The gaps that cut the window (a sample s is in a gap for from < s < to).
  const double lo = x - half_width_ - step_, hi = x + half_width_ + step_;
  std::vector<RailSurface::Gap> cut;
  for (const RailSurface::Gap& g : gaps_)
    if (g.to > lo && g.from < hi) cut.push_back(g);
  if (cut.empty()) return {contact(x)};
  // Per piece its best sample, the samples visited in contact(x)'s order (the
  // centre first, then from the left, a strictly lower value replacing).
  const std::size_t n = cut.size() + 1;
  std::vector<Contact> best(n);
  std::vector<int> kbest(n, INT_MIN);
  auto visit = [&](int k) {
    const double d = k * step_, s = x + d;
    std::size_t piece = 0;
    for (const RailSurface::Gap& g : cut) {
      if (s > g.from && s < g.to) return;  // no rail
      if (s >= g.to) ++piece;
    }
    const double v = (k == 0 ? base_->depth(x) : base_->depth(s) + lift(d));
    if (kbest[piece] == INT_MIN || v < best[piece].depth) {
      best[piece] = {v, k == 0 ? x : s};
      kbest[piece] = k;
    }
  };
  visit(0);
  for (int k = -half_steps_; k <= half_steps_; ++k)
    if (k != 0) visit(k);
  std::vector<Contact> out;
  for (std::size_t p = 0; p < n; ++p)
    if (kbest[p] != INT_MIN) out.push_back(refined(x, kbest[p], best[p]));
  return out;
}

std::string WheelEnvelope::describe() const {
  return fmt::format("{}; contact filter: wheel of radius {:.6g} m (geometric envelope, rigid rail)", base_->describe(),
                     radius_);
}

}  // namespace raildyn
