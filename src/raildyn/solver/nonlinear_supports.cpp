#include "raildyn/solver/nonlinear_supports.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <utility>

#include "raildyn/core/error.hpp"
#include "raildyn/track/sleeper_void.hpp"

namespace raildyn {

std::vector<NonlinearElement> nonlinear_elements(const Track& track) {
  std::vector<NonlinearElement> out;
  const auto element = [](int support, NonlinearKind kind, int rail) {
    NonlinearElement e;
    e.support = support;
    e.kind = kind;
    e.rail = rail;
    return e;
  };
  const auto& sup = track.spec().supports;
  for (int i = 0; i < track.supports(); ++i)
    for (int r = 0; r < track.rails(); ++r) {
      const SupportModel& s = sup[static_cast<std::size_t>(i)].seat_model(r);
      const SeatDofs& seat = track.seat(i, r);
      if (pad_is_nonlinear(s)) {  // Δ = w_rail − z_seat
        NonlinearElement e = element(i, NonlinearKind::pad, r);
        e.dof = {track.support_rail_dof(i, r), seat.dof[0], seat.dof[1], -1, -1};
        e.coef = {1.0, -seat.coef[0], -seat.coef[1], 0.0, 0.0};
        out.push_back(e);
      }
      if (distributed_void(track.spec(), s)) {
        if (!s.ballast_gap) continue;  // void_unsupported: linear, the layer over the span left out
        // One element per node of the lumped layer over the void's span:
        // Δ_j = w_j − z_b (track/sleeper_void.hpp).
        const SleeperSpec& sl = track.spec().sleeper;
        const std::vector<int>& beam = track.sleeper_beam_dofs(i);
        for (const LayerNode& q : layer_nodes(track.sleeper_nodes(), void_span(track.spec(), s, r))) {
          NonlinearElement e = element(i, NonlinearKind::ballast, r);
          e.dof[0] = beam[static_cast<std::size_t>(2 * q.node)];
          e.coef[0] = 1.0;
          e.dof[1] = track.ballast_dof(i, r);
          e.coef[1] = -1.0;
          e.layer_element = q.node;
          SupportModel law;
          law.ballast = Kelvin{sl.foundation.stiffness * q.length, sl.foundation.damping * q.length};
          law.ballast_gap = s.ballast_gap;
          e.law = std::make_shared<const SupportModel>(std::move(law));
          out.push_back(std::move(e));
        }
        continue;
      }
      if (ballast_is_nonlinear(s)) {  // Δ = z_seat − z_ballast mass (or the ground)
        NonlinearElement e = element(i, NonlinearKind::ballast, r);
        e.dof = {seat.dof[0], seat.dof[1], track.ballast_dof(i, r), -1, -1};
        e.coef = {seat.coef[0], seat.coef[1], -1.0, 0.0, 0.0};
        out.push_back(e);
      }
    }
  return out;
}

const SupportModel& element_model(const Track& track, const NonlinearElement& e) {
  if (e.law) return *e.law;
  return track.spec().supports[static_cast<std::size_t>(e.support)].seat_model(e.rail);
}

std::string describe(const Track& track, const NonlinearElement& e) {
  return fmt::format(
      "sleeper {} (x = {} m) {}{}{}", e.support + 1,  // 1-based, as [[track.void]] sleeper
      track.spec().supports[static_cast<std::size_t>(e.support)].position,
      track.rails() == 2 ? (e.rail == 0 ? "left " : "right ") : "", e.kind == NonlinearKind::pad ? "pad" : "ballast",
      e.layer_element >= 0 ? fmt::format(" (distributed, at sleeper node {})", e.layer_element + 1) : std::string());
}

ElementForce element_force(const Track& track, const NonlinearElement& e, double d, double rate) {
  const SupportModel& s = element_model(track, e);
  return e.kind == NonlinearKind::pad ? pad_force_law(s, d, rate) : ballast_force_law(s, d, rate);
}

ElementForce correction_force(const Track& track, const NonlinearElement& e, double d, double rate) {
  const SupportModel& s = element_model(track, e);
  const Kelvin& ref = e.kind == NonlinearKind::pad ? s.pad : s.ballast;
  ElementForce f = element_force(track, e, d, rate);
  f.force -= ref.stiffness * d + ref.damping * rate;
  f.stiffness -= ref.stiffness;
  f.damping -= ref.damping;
  return f;
}

namespace {

// ∫₀^Δ F_table, the table extended by its first slope below 0 and its last
// slope beyond its last point (as table_force in support_law.cpp).
double table_energy(const std::vector<std::array<double, 2>>& c, double d) {
  const std::size_t n = c.size();
  std::size_t i = 0;
  if (d > 0) {
    auto it =
        std::upper_bound(c.begin(), c.end(), d, [](double v, const std::array<double, 2>& p) { return v < p[0]; });
    i = std::min<std::size_t>(static_cast<std::size_t>(it - c.begin()), n - 1) - 1;
  }
  double energy = 0;
  for (std::size_t k = 0; k < i; ++k) energy += 0.5 * (c[k][1] + c[k + 1][1]) * (c[k + 1][0] - c[k][0]);
  const double slope = (c[i + 1][1] - c[i][1]) / (c[i + 1][0] - c[i][0]), x = d - c[i][0];
  return energy + c[i][1] * x + 0.5 * slope * x * x;
}

}  // namespace

StepLawValue step_correction(const SupportModel& s, NonlinearKind kind, double a, double w, double d, int side) {
  StepLawValue v;
  v.kink = std::numeric_limits<double>::quiet_NaN();
  if (kind == NonlinearKind::pad) {
    // The pad's damping is the reference's: R = F_el(Δ) − k_p Δ.
    const ElementForce f = pad_force_law(s, d, 0.0);
    v.force = f.force - s.pad.stiffness * d;
    v.slope = f.stiffness - s.pad.stiffness;
    if (s.pad_model == PadModel::table) {
      v.potential = table_energy(s.pad_curve, d) - 0.5 * s.pad.stiffness * d * d;
    } else {
      const double over = std::max(d - s.pad_knee, 0.0);
      v.potential = 0.5 * (s.pad_upper_stiffness - s.pad.stiffness) * over * over;
    }
    return v;
  }
  // Voided ballast: F = max(0, k (Δ − g) + c Δ̇) for Δ > g with Δ̇ = aΔ − w, i.e.
  // F = s (Δ − Δ*) for Δ > Δc = max(g, Δ*), s = k + a c, Δ* = (k g + c w)/s;
  // reference L = k Δ + c Δ̇ = s Δ − c w.
  const double k = s.ballast.stiffness, c = s.ballast.damping, g = *s.ballast_gap;
  const double sl = k + a * c;
  if (!(sl > 0)) {
    v.kink = g;
    return v;  // no ballast stiffness nor damping: nothing to correct
  }
  const double dstar = (k * g + c * w) / sl, dc = std::max(g, dstar);
  v.kink = dc;
  const double lin = sl * d - c * w;
  const double lin_energy = 0.5 * sl * d * d - c * w * d;
  if (d > dc || (d == dc && side > 0)) {
    v.force = sl * (d - dstar) - lin;
    v.slope = 0;
    v.potential = 0.5 * sl * ((d - dstar) * (d - dstar) - (dc - dstar) * (dc - dstar)) - lin_energy;
  } else {
    v.force = -lin;
    v.slope = -sl;
    v.potential = -lin_energy;
  }
  return v;
}

Kelvin tangent_element(const SupportModel& s, NonlinearKind kind, double d) {
  if (kind == NonlinearKind::pad) return {pad_force_law(s, d, 0.0).stiffness, s.pad.damping};
  if (s.ballast_gap && d < *s.ballast_gap) return {0.0, 0.0};
  return s.ballast;
}

namespace {

/// Replaces a nonlinear seat element by its tangent Kelvin element t.
void linearise(SupportModel& s, NonlinearKind kind, const Kelvin& t) {
  if (kind == NonlinearKind::pad) {
    s.pad = t;
    s.pad_model = PadModel::kelvin;
    s.pad_curve.clear();
    s.pad_knee = 0;
    s.pad_upper_stiffness = 0;
  } else {
    s.ballast = t;
    s.ballast_gap.reset();
  }
}

/// The seat model of rail r of s, to be changed on its own: on two rails the
/// right seat gets its own copy first (so that the left seat's change does
/// not reach it).
SupportModel& own_seat(SupportSpec& s, int rails, int r) {
  if (rails == 2 && !s.right_seat) s.right_seat = s.model();
  return r == 1 ? *s.right_seat : static_cast<SupportModel&>(s);
}

/// A void on distributed ballast, linearised: hanging (the layer over its
/// span removed) or bonded (the layer there).
void linearise_void(SupportModel& s, bool touching) {
  s.void_unsupported = !touching;
  s.ballast_gap.reset();
}

}  // namespace

TrackSpec linearised_track_spec(const Track& track, const Eigen::VectorXd* u) {
  TrackSpec spec = track.spec();
  // Per seat with a void on distributed ballast: how many of its samples touch.
  std::map<std::pair<int, int>, std::array<int, 2>> samples;  // (support, rail) → {open, touching}
  for (const NonlinearElement& e : nonlinear_elements(track)) {
    SupportModel& s = own_seat(spec.supports[static_cast<std::size_t>(e.support)], spec.rails, e.rail);
    const double d = u ? element_compression(e, *u) : 0.0;
    if (e.layer_element >= 0) {
      samples[{e.support, e.rail}][tangent_element(element_model(track, e), e.kind, d).stiffness > 0 ? 1 : 0] += 1;
      continue;
    }
    linearise(s, e.kind, tangent_element(element_model(track, e), e.kind, d));
  }
  for (const auto& [seat, n] : samples) {
    if (n[0] > 0 && n[1] > 0)
      throw NumericalError(fmt::format(
          "the linearised track: the void under sleeper {} ({} rail seat) on the distributed ballast touches in "
          "part ({} of {} samples of its layer); a linear track holds a void that touches everywhere or nowhere",
          seat.first + 1, seat.second == 0 ? "left" : "right", n[1], n[0] + n[1]));
    linearise_void(own_seat(spec.supports[static_cast<std::size_t>(seat.first)], spec.rails, seat.second), n[1] > 0);
  }
  return spec;
}

TrackSpec linearised_track_spec(const TrackSpec& spec) {
  TrackSpec out = spec;
  for (std::size_t i = 0; i < out.supports.size(); ++i)
    for (int r = 0; r < out.rails; ++r) {
      const SupportModel& original = spec.supports[i].seat_model(r);
      for (NonlinearKind kind : {NonlinearKind::pad, NonlinearKind::ballast})
        if (kind == NonlinearKind::pad ? pad_is_nonlinear(original) : ballast_is_nonlinear(original)) {
          SupportModel& s = own_seat(out.supports[i], out.rails, r);
          if (kind == NonlinearKind::ballast && distributed_void(spec, original))
            linearise_void(s, *original.ballast_gap <= 0);  // unloaded: Δ = 0 touches for g = 0 only
          else
            linearise(s, kind, tangent_element(original, kind, 0.0));
        }
    }
  return out;
}

std::string linearisation_note(const TrackSpec& spec) {
  int pads = 0, open = 0, closed = 0;
  for (const SupportSpec& p : spec.supports)
    for (int r = 0; r < spec.rails; ++r) {
      const SupportModel& s = p.seat_model(r);
      pads += pad_is_nonlinear(s) ? 1 : 0;
      if (ballast_is_nonlinear(s)) (*s.ballast_gap > 0 ? open : closed) += 1;
    }
  if (pads + open + closed == 0) return "";
  return fmt::format(
      "linearised about the unloaded track (docs/theory.md §1.9): {} nonlinear pad(s) at their first slope, {} "
      "voided sleeper(s) with a gap > 0 without ballast (hanging on the pad), {} with gap 0 bonded",
      pads, open, closed);
}

std::vector<std::pair<int, bool>> voided_contact_state(const Track& track, const Eigen::VectorXd& u) {
  std::vector<std::pair<int, bool>> out;
  int last_support = -1, last_rail = -1;
  for (const NonlinearElement& e : nonlinear_elements(track))
    if (e.kind == NonlinearKind::ballast) {
      const bool touching = element_compression(e, u) >= *element_model(track, e).ballast_gap;
      if (e.layer_element >= 0 && e.support == last_support && e.rail == last_rail) {
        out.back().second = out.back().second || touching;  // a distributed void touches where any sample does
        continue;
      }
      out.emplace_back(e.support, touching);
      last_support = e.layer_element >= 0 ? e.support : -1;
      last_rail = e.rail;
    }
  return out;
}

}  // namespace raildyn
