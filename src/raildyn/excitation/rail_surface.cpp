#include "raildyn/excitation/rail_surface.hpp"

#include <fmt/format.h>

#include <cmath>

#include "raildyn/core/error.hpp"

namespace raildyn {

RailSurface::RailSurface(std::vector<std::shared_ptr<const Irregularity>> parts, std::vector<Gap> gaps,
                         double gap_depth)
    : parts_(std::move(parts)), gaps_(std::move(gaps)), gap_depth_(gap_depth) {
  for (const auto& p : parts_)
    if (!p) throw InputError("rail surface: a null irregularity");
  for (const Gap& g : gaps_)
    if (!(std::isfinite(g.from) && std::isfinite(g.to) && g.from < g.to))
      throw InputError(fmt::format("rail surface: gap ({}, {}) m must have from < to", g.from, g.to));
  if (!(std::isfinite(gap_depth) && gap_depth > 0))
    throw InputError(fmt::format("rail surface: gap depth {} m must be finite and > 0", gap_depth));
}

double RailSurface::depth(double x) const {
  for (const Gap& g : gaps_)
    if (x > g.from && x < g.to) return gap_depth_;
  double r = 0;
  for (const auto& p : parts_) r += p->depth(x);
  return r;
}

std::string RailSurface::describe() const {
  std::string s;
  for (const auto& p : parts_) s += (s.empty() ? "" : " + ") + p->describe();
  for (const Gap& g : gaps_)
    s += fmt::format("{}joint gap {:.4g} mm at x = {:.6g} m", s.empty() ? "" : " + ", (g.to - g.from) * 1e3,
                     0.5 * (g.from + g.to));
  return s.empty() ? "smooth rail" : s;
}

}  // namespace raildyn
