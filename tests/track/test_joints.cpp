// Rail joints (hinge, fishplate, gap) and rail zones in the assembled track:
// statics against the continuous rail, two separate rails, closed forms of
// cantilevers with an elastic hinge or a section change, and a fishplate
// against an independent flexibility calculation (docs/theory.md §1.8).
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "../support/diff_track.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/track/track.hpp"

namespace raildyn {
namespace {

using testing::diff_track_a;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Static state under a point force P at x_f.
Eigen::VectorXd static_state(const Track& t, double x_f, double p) {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> k(t.stiffness());
  EXPECT_EQ(k.info(), Eigen::Success);
  const RailInterpolation f = t.rail_at(x_f);
  Eigen::VectorXd load = Eigen::VectorXd::Zero(t.dofs());
  for (int i = 0; i < 4; ++i)
    if (f.dofs[i] >= 0) load[f.dofs[i]] += p * f.w[i];
  return k.solve(load);
}

/// Exact static rail deflection at x_r under P at x_f (bubble included).
double deflection(const Track& t, double x_f, double x_r, double p) {
  const Eigen::VectorXd u = static_state(t, x_f, p);
  const RailInterpolation f = t.rail_at(x_f), r = t.rail_at(x_r);
  return t.rail_value(u, r) + t.bubble(r, f) * p;
}

JointSpec hinge(double x, double k_theta, double k_s, double gap = 0) {
  JointSpec j;
  j.position = x;
  j.rotational_stiffness = k_theta;
  j.shear_stiffness = k_s;
  j.gap = gap;
  return j;
}

TEST(Joints, WeldedJointIsTheContinuousRail) {
  // A welded joint (inf, inf) shares both DOFs of its two rail ends: the same
  // matrices as the continuous rail with a node at the joint, bit for bit.
  for (double xj : {6.5, 6.3}) {  // at mid-span (a mesh node anyway), off the regular nodes
    TrackSpec continuous = diff_track_a(20, 6);
    continuous.extra_nodes = {xj};
    TrackSpec welded = diff_track_a(20, 6);
    welded.joints = {hinge(xj, kInf, kInf)};
    const Track a(continuous), b(welded);
    ASSERT_EQ(a.dofs(), b.dofs());
    EXPECT_EQ(a.elements(), b.elements());
    EXPECT_EQ(b.nodes().size(), a.nodes().size() + 1);  // both rail ends are nodes
    EXPECT_EQ((a.stiffness() - b.stiffness()).norm(), 0.0);
    EXPECT_EQ((a.mass() - b.mass()).norm(), 0.0);
    EXPECT_EQ((a.damping() - b.damping()).norm(), 0.0);
    for (double xf : {xj, xj - 0.02, xj + 0.03, 3.0})
      for (double xr : {xj, xj - 0.01, xj + 0.04, xj - 0.5, 9.0}) {
        const double wa = deflection(a, xf, xr, 100e3), wb = deflection(b, xf, xr, 100e3);
        EXPECT_NEAR(wb, wa, 1e-9 * std::abs(deflection(a, xf, xf, 100e3))) << xf << " " << xr;
      }
  }
}

TEST(Joints, FreeJointIsTwoSeparateRails) {
  // (0, 0): the rails on either side are independent, each with a free end at
  // the joint. Compared with two tracks built separately.
  const double xj = 6.5;
  TrackSpec jointed = diff_track_a(20, 6);
  jointed.joints = {hinge(xj, 0, 0)};
  TrackSpec left = diff_track_a(20, 6), right = diff_track_a(20, 6);
  left.length = xj;
  left.right_end = RailEnd::free;
  left.supports.resize(10);
  right.length = 13.0 - xj;
  right.left_end = RailEnd::free;
  right.supports.erase(right.supports.begin(), right.supports.begin() + 10);
  for (auto& s : right.supports) s.position -= xj;
  const Track t(jointed), l(left), r(right);
  EXPECT_EQ(t.dofs(), l.dofs() + r.dofs());
  EXPECT_EQ(t.elements(), l.elements() + r.elements());
  for (double xf : {3.1, 6.45, 6.5 - 1e-9}) {  // loads on the left rail
    const double scale = std::abs(deflection(l, xf, xf, 1.0));
    for (double xr : {0.9, 5.0, 6.4, 6.5 - 1e-9, xf})
      EXPECT_NEAR(deflection(t, xf, xr, 1.0), deflection(l, xf, xr, 1.0), 1e-9 * scale) << xf << " " << xr;
    for (double xr : {6.5, 6.6, 9.0}) EXPECT_EQ(deflection(t, xf, xr, 1.0), 0.0) << xf << " " << xr;
  }
  for (double xf : {6.5, 6.55, 10.0}) {  // loads on the right rail (x = 6.5 is its end)
    const double scale = std::abs(deflection(r, xf - xj, xf - xj, 1.0));
    for (double xr : {6.5, 6.52, 8.0, 12.9, xf})
      EXPECT_NEAR(deflection(t, xf, xr, 1.0), deflection(r, xf - xj, xr - xj, 1.0), 1e-9 * scale) << xf << " " << xr;
    EXPECT_EQ(deflection(t, xf, 3.0, 1.0), 0.0);
  }
}

/// Closed form: rail clamped at x = 0, free at its right end, a hinge
/// (k_θ, k_s, gap g) at x_j; static deflection G(x, y) at x under a unit force
/// at y on the right rail (y ≥ x_R), without supports. The left rail is a
/// cantilever loaded at its tip x_L by the force 1 and the moment (y − x_L);
/// the joint opens by Δw = 1/k_s, Δθ = (y − x_j)/k_θ; the right rail is a
/// cantilever clamped at x_R in the moving frame (w_R, θ_R).
struct HingedCantilever {
  double ei, kga, xj, gap, kt, ks;  // kga = inf: Euler–Bernoulli

  double green(double a, double b) const {  // cantilever Green's function, distances from the clamp
    const double lo = std::min(a, b), hi = std::max(a, b);
    return lo * lo * (3 * hi - lo) / (6 * ei) + lo / kga;
  }
  double operator()(double x, double y) const {
    const double xl = xj - gap / 2, xr = xj + gap / 2;
    if (y < xr) return (*this)(y, x);  // reciprocity
    const double m = y - xl;
    if (x < xr) return green(x, xl) + m * x * x / (2 * ei);  // x = x_j with gap 0: the right rail (as rail_at)
    const double wl = green(xl, xl) + m * xl * xl / (2 * ei), tl = xl * xl / (2 * ei) + m * xl / ei;
    const double tr = tl + (y - xj) / kt, wr = wl + gap / 2 * (tl + tr) + 1 / ks;
    return wr + tr * (x - xr) + green(x - xr, y - xr);
  }
};

TEST(Joints, HingeMatchesTheCantileverClosedFormAndTheBubbleHoldsNextToIt) {
  // Clamped–free rail, an elastic hinge, one support (pad and ballast in
  // series) at x_s; the load is inside the first element right of the joint,
  // so the bubble (theory §1.3) is needed for the deflection under it.
  for (const bool timoshenko : {false, true})
    for (const double gap : {0.0, 0.005}) {
      const RailSection sec = testing::uic60_timoshenko();
      TrackSpec t;
      t.rail_model = timoshenko ? RailModel::timoshenko : RailModel::euler_bernoulli;
      t.section = sec;
      if (!timoshenko) t.section.rotary_inertia = 0;
      t.length = 3.0;
      t.right_end = RailEnd::free;
      SupportSpec s;
      s.pad = {50e6, 0};
      s.sleeper_mass = 100;
      s.ballast = {200e6, 0};
      s.position = 2.5;
      t.supports = {s};
      t.elements_per_bay = 24;
      const double xj = 1.2;
      t.joints = {hinge(xj, 2e6, 5e8, gap)};
      const Track track(t);
      const double xr = xj + gap / 2;
      const RailInterpolation first = track.rail_at(xr + 1e-4);
      ASSERT_GE(first.element, 0);
      const double le = track.element_length(first.element);
      EXPECT_EQ(track.nodes()[track.element_node(first.element)], xr);
      const double y = xr + 0.37 * le;

      const HingedCantilever g{sec.bending_stiffness, timoshenko ? sec.shear_stiffness : kInf, xj, gap, 2e6, 5e8};
      const double k = 50e6 * 200e6 / (50e6 + 200e6), xs = 2.5;
      const double ws = g(xs, y) / (1 + k * g(xs, xs));  // the support's reaction k w_s
      auto exact = [&](double x) { return g(x, y) - g(x, xs) * k * ws; };
      const double scale = exact(y);
      for (double x : {y, xr + 0.1 * le, xr + 0.9 * le, xr, 0.6, xj - gap / 2, 2.0, 2.5, 2.8, 3.0}) {
        EXPECT_NEAR(deflection(track, y, x, 1.0), exact(x), 1e-9 * scale)
            << (timoshenko ? "Timoshenko" : "Euler") << " gap " << gap << " x " << x;
      }
      // Without the bubble the deflection under the load would be wrong by c(ξ)
      // (measured: 2.6e-5 of it for Euler, more for Timoshenko), ≫ the tolerance:
      const Eigen::VectorXd u = static_state(track, y, 1.0);
      const RailInterpolation at = track.rail_at(y);
      EXPECT_GT(std::abs(track.rail_value(u, at) - exact(y)), 1e-6 * scale);
    }
}

/// Cantilever Green's function of a beam clamped at distance 0 [m/N].
double cantilever(double ei, double kga, double a, double b) {
  const double lo = std::min(a, b), hi = std::max(a, b);
  return lo * lo * (3 * hi - lo) / (6 * ei) + lo / kga;
}

TEST(Joints, FishplateMatchesAnIndependentFlexibilityCalculation) {
  // Rail clamped at both ends, cut at x_j (k_θ = k_s = 0) and held together
  // only by the joint bar: a free–free Euler beam on 2 × 2 bolt springs. The
  // flexibility method: bolt forces F_k (on the bar, down positive) and the
  // bar's rigid motion (a, b) from compatibility F_k = k_b (w_rail − w_bar)
  // and the bar's equilibrium Σ F_k = Σ F_k (x_k − x_j) = 0; each rail piece
  // is a cantilever from its clamped end, the bar's elastic part that of a
  // beam clamped at its centre (exact for a self-equilibrated load).
  const RailSection sec = testing::uic60_timoshenko();
  const double len = 3.0, xj = 1.4, lb = 0.6, eib = 2e6, kb = 3e8;
  for (const double gap : {0.0, 0.01}) {
    TrackSpec t;
    t.rail_model = RailModel::timoshenko;
    t.section = sec;
    t.length = len;
    SupportSpec s;  // Track needs a support: a negligible one (5e-7 N/m)
    s.pad = {1e-6, 0};
    s.sleeper_mass = 1;
    s.ballast = {1e-6, 0};
    s.position = 2.6;
    t.supports = {s};
    t.elements_per_bay = 30;
    JointSpec j = hinge(xj, 0, 0, gap);
    j.type = JointType::fishplate;
    j.bending_stiffness = eib;
    j.mass_per_length = 30;
    j.length = lb;
    j.bolt_stiffness = kb;
    j.bolts_per_side = 2;
    t.joints = {j};
    const Track track(t);
    EXPECT_EQ(track.joint_bar_dofs(0).size(), 2u * 7u);  // w, θ at the ends, 4 bolts, centre

    const double xl = xj - gap / 2, xr = xj + gap / 2;
    const double bolts[4] = {xj - 0.225, xj - 0.075, xj + 0.075, xj + 0.225};
    auto rail = [&](double x, double y) {  // rail pieces: cantilevers from x = 0 and x = len
      const bool right = x >= xr;          // x = x_j with gap 0: the right rail (as rail_at)
      if (right != (y >= xr)) return 0.0;  // (x_L < x < x_R is not asked for)
      return right ? cantilever(sec.bending_stiffness, sec.shear_stiffness, len - x, len - y)
                   : cantilever(sec.bending_stiffness, sec.shear_stiffness, x, y);
    };
    auto bar = [&](double x, double y) {
      if ((x - xj) * (y - xj) <= 0) return 0.0;
      return cantilever(eib, kInf, std::abs(x - xj), std::abs(y - xj));
    };
    for (const double y : {xr + 0.11, xl - 0.3, xr + 0.4}) {
      Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Zero();
      Eigen::Matrix<double, 6, 1> rhs = Eigen::Matrix<double, 6, 1>::Zero();
      for (int k = 0; k < 4;
           ++k) {  // F_k/k_b + Σ_m (G_rail + G_bar)(x_k, x_m) F_m + a + b (x_k − x_j) = G_rail(x_k, y)
        a(k, k) += 1 / kb;
        for (int m = 0; m < 4; ++m) a(k, m) += rail(bolts[k], bolts[m]) + bar(bolts[k], bolts[m]);
        a(k, 4) = 1;
        a(k, 5) = bolts[k] - xj;
        rhs[k] = rail(bolts[k], y);
        a(4, k) = 1;
        a(5, k) = bolts[k] - xj;
      }
      const Eigen::Matrix<double, 6, 1> sol = a.fullPivLu().solve(rhs);
      auto exact = [&](double x) {
        double w = rail(x, y);
        for (int m = 0; m < 4; ++m) w -= rail(x, bolts[m]) * sol[m];
        return w;
      };
      const double scale = std::abs(exact(y));
      for (double x : {y, 0.5, xl - 0.2, bolts[0], bolts[1], xl, xr, bolts[2], xr + 0.05, 2.0, 2.9})
        EXPECT_NEAR(deflection(track, y, x, 1.0), exact(x), 1e-9 * scale) << "gap " << gap << " y " << y << " x " << x;
      // The bar is loaded by the bolts alone: the bolt forces balance.
      EXPECT_NEAR(sol[0] + sol[1] + sol[2] + sol[3], 0.0, 1e-12);
    }
  }
}

TEST(Joints, FishplateKeepsTheMatricesNarrowlyBanded) {
  // Bar DOFs are numbered along x between the rail's: the half bandwidth
  // grows by a few DOFs only (the time integrator's band LDLᵀ).
  auto bandwidth = [](const Eigen::SparseMatrix<double>& a) {
    long b = 0;
    for (int k = 0; k < a.outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(a, k); it; ++it)
        b = std::max<long>(b, std::abs(static_cast<long>(it.row()) - static_cast<long>(it.col())));
    return b;
  };
  TrackSpec t = diff_track_a(30, 6);
  const long plain = bandwidth(Track(t).stiffness());
  JointSpec j = hinge(9.75, 0, 0, 0.006);  // mid-span between the sleepers at 9.425 and 10.075 m
  j.type = JointType::fishplate;
  j.bending_stiffness = 2e6;
  j.mass_per_length = 30;
  j.length = 0.6;
  j.bolt_stiffness = 3e8;
  j.bolts_per_side = 3;
  t.joints = {j};
  const Track track(t);
  const long jointed = bandwidth(track.stiffness());
  EXPECT_EQ(bandwidth(track.mass()), jointed);
  EXPECT_LE(jointed, plain + 4) << "plain " << plain;
}

TEST(Joints, RailInterpolationAtAndInsideAJoint) {
  TrackSpec t = diff_track_a(20, 6);
  t.joints = {hinge(6.5, 1e6, 1e8, 0.0), hinge(9.1, 1e6, 1e8, 0.008)};
  const Track track(t);
  // Gap 0: x_j is the right-hand rail's first node (ξ = 0); just left of it, the left rail.
  const int n0 = track.joint_node(0);
  EXPECT_EQ(track.nodes()[n0], 6.5);
  EXPECT_EQ(track.nodes()[n0 + 1], 6.5);
  const RailInterpolation at = track.rail_at(6.5), before = track.rail_at(std::nextafter(6.5, 0.0));
  EXPECT_EQ(track.element_node(at.element), n0 + 1);
  EXPECT_EQ(at.xi, 0.0);
  EXPECT_EQ(track.element_node(before.element), n0 - 1);
  EXPECT_NE(at.dofs[0], before.dofs[2]);  // two rail ends, two w DOFs
  // Gap: its ends belong to their rails; inside, linear between the two ends.
  const int n1 = track.joint_node(1);
  EXPECT_DOUBLE_EQ(track.nodes()[n1], 9.096);
  EXPECT_DOUBLE_EQ(track.nodes()[n1 + 1], 9.104);
  const RailInterpolation xl = track.rail_at(track.nodes()[n1]), xr = track.rail_at(track.nodes()[n1 + 1]);
  EXPECT_EQ(track.element_node(xl.element), n1 - 1);
  EXPECT_EQ(xl.xi, 1.0);
  EXPECT_EQ(track.element_node(xr.element), n1 + 1);
  EXPECT_EQ(xr.xi, 0.0);
  const RailInterpolation in = track.rail_at(9.098);
  EXPECT_EQ(in.element, -3);  // −2 − joint index
  EXPECT_NEAR(in.xi, 0.25, 1e-9);
  EXPECT_EQ(in.dofs[0], xl.dofs[2]);
  EXPECT_EQ(in.dofs[2], xr.dofs[0]);
  EXPECT_NEAR(in.w[0], 0.75, 1e-9);
  EXPECT_EQ(in.w[1], 0.0);
  EXPECT_NEAR(in.w[2], 0.25, 1e-9);
  EXPECT_EQ(in.w[3], 0.0);
  EXPECT_EQ(track.bubble(in, in), 0.0);
  // A load in the gap is shared by the two rail ends: the same as (1−ξ)P at
  // x_L plus ξP at x_R, which the static state shows.
  const Eigen::VectorXd u = static_state(track, 9.098, 1.0);
  const Eigen::VectorXd ul = static_state(track, track.nodes()[n1], 0.75),
                        ur = static_state(track, track.nodes()[n1 + 1], 0.25);
  EXPECT_LT((u - ul - ur).norm(), 1e-12 * u.norm());
  // Probes (extra nodes) inside a gap add no node.
  t.extra_nodes = {9.099};
  EXPECT_EQ(Track(t).nodes().size(), track.nodes().size());
  EXPECT_EQ(rail_mesh_nodes(t), Track(t).nodes());
}

TEST(RailZones, ElementsTakeTheZonesSectionAndACantileverMatchesTheClosedForm) {
  // Clamped rail, EI1 on [0, a), EI2 (and κGA2) on [a, L): deflection at the
  // support point x_P under a load there, the rail beyond unloaded:
  //   f = [(x_P³ − (x_P − a)³)/3]/EI1 + (x_P − a)³/(3 EI2) + a/κGA1 + (x_P − a)/κGA2,
  // and with the support spring k: w = P f/(1 + k f).
  const RailSection s1 = testing::uic60_timoshenko();
  RailSection s2 = s1;
  s2.bending_stiffness = 4.1e6;
  s2.shear_stiffness = 180e6;
  s2.mass_per_length = 50;
  TrackSpec t;
  t.rail_model = RailModel::timoshenko;
  t.section = s1;
  t.length = 3.0;
  t.right_end = RailEnd::free;
  SupportSpec s;
  s.pad = {80e6, 0};
  s.sleeper_mass = 100;
  s.ballast = {80e6, 0};
  s.position = 2.4;
  t.supports = {s};
  t.elements_per_bay = 10;
  const double a = 1.13;
  t.rail_zones = {RailSectionZone{a, 3.0, s2}};
  const Track track(t);
  EXPECT_NE(std::find(track.nodes().begin(), track.nodes().end(), a), track.nodes().end());
  for (int e = 0; e < track.elements(); ++e) {
    const double mid = track.nodes()[track.element_node(e)] + 0.5 * track.element_length(e);
    EXPECT_EQ(track.element_section(e), mid < a ? s1 : s2) << e;
  }
  const double xp = 2.4, b = xp - a, k = 40e6;
  const double f = (std::pow(xp, 3) - std::pow(b, 3)) / 3 / s1.bending_stiffness +
                   std::pow(b, 3) / 3 / s2.bending_stiffness + a / s1.shear_stiffness + b / s2.shear_stiffness;
  EXPECT_NEAR(deflection(track, xp, xp, 1.0), f / (1 + k * f), 1e-10 * f);
  // The whole rail as one zone is the rail with that section, exactly.
  TrackSpec all = t, plain = t;
  all.rail_zones = {RailSectionZone{0.0, 3.0, s2}};
  plain.section = s2;
  plain.rail_zones.clear();
  EXPECT_EQ((Track(all).stiffness() - Track(plain).stiffness()).norm(), 0.0);
  EXPECT_EQ((Track(all).mass() - Track(plain).mass()).norm(), 0.0);
}

TEST(Joints, RejectsBadJointsAndZones) {
  auto rejects = [](const TrackSpec& t, const std::string& part) {
    try {
      const Track track(t);
      ADD_FAILURE() << "accepted, expected: " << part;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  const TrackSpec base = diff_track_a(20, 6);
  auto with = [&](JointSpec j) {
    TrackSpec t = base;
    t.joints = {j};
    return t;
  };
  JointSpec fish = hinge(6.5, 0, 0);
  fish.type = JointType::fishplate;
  fish.bending_stiffness = 2e6;
  fish.mass_per_length = 30;
  fish.length = 0.5;
  fish.bolt_stiffness = 3e8;
  EXPECT_NO_THROW(Track(with(fish)));
  rejects(with(hinge(13.0, 0, 0)), "inside the rail");
  rejects(with(hinge(-1.0, 0, 0)), "inside the rail");
  rejects(with(hinge(6.175, 1, 1)), "is on the joint");       // on a sleeper
  rejects(with(hinge(6.1755, 1, 1)), "is on the joint");      // within 1 mm
  rejects(with(hinge(6.18, 1, 1, 0.02)), "is on the joint");  // a sleeper inside the gap
  rejects(with(hinge(6.5, -1, 1)), "must be >= 0");
  rejects(with(hinge(6.5, 1, std::nan(""))), "must be >= 0");
  rejects(with(hinge(6.5, 1, 1, -0.01)), "gap");
  rejects(with(hinge(6.5, kInf, 1e8, 0.005)), "finite rotational and shear");
  for (auto [field, what] :
       {std::pair{&JointSpec::bending_stiffness, "bending stiffness"},
        std::pair{&JointSpec::mass_per_length, "mass per length"}, std::pair{&JointSpec::length, "length"},
        std::pair{&JointSpec::bolt_stiffness, "bolt stiffness"}}) {
    JointSpec j = fish;
    j.*field = 0;
    rejects(with(j), what);
    j.*field = kInf;
    rejects(with(j), what);
  }
  JointSpec j = fish;
  j.bolts_per_side = 0;
  rejects(with(j), "bolts per side");
  j = fish;
  j.gap = 0.2;  // innermost bolts at ±0.0625 m
  rejects(with(j), "lie in the gap");
  j = fish;
  j.position = 0.2;
  j.length = 0.5;
  rejects(with(j), "must lie inside the rail");
  TrackSpec two = base;
  two.joints = {fish, hinge(6.7, 1, 1)};  // inside the bar [6.25, 6.75]
  rejects(two, "overlaps joint 0");
  JointSpec fish2 = fish;
  fish2.position = 7.0;  // bars [6.25, 6.75] and [6.75, 7.25] touch: allowed; 6.9 overlaps
  two.joints = {fish, fish2};
  EXPECT_NO_THROW(Track{two});
  two.joints[1].position = 6.9;
  rejects(two, "overlaps joint 0");
  two.joints = {hinge(7.0, 1, 1), hinge(6.5, 1, 1)};
  rejects(two, "sorted");
  // A rail piece held by nothing: between two free joints with no sleeper.
  two.joints = {hinge(6.3, 0, 0), hinge(6.6, 0, 0)};
  rejects(two, "fall freely");
  two.joints = {hinge(6.3, 1e6, 1e8), hinge(6.6, 0, 0)};
  EXPECT_NO_THROW(Track{two});
  // Zones.
  TrackSpec z = base;
  z.rail_zones = {RailSectionZone{2.0, 1.0, base.section}};
  rejects(z, "from < to");
  z.rail_zones = {RailSectionZone{2.0, 14.0, base.section}};
  rejects(z, "must lie on the rail");
  z.rail_zones = {RailSectionZone{1.0, 3.0, base.section}, RailSectionZone{2.0, 4.0, base.section}};
  rejects(z, "overlaps rail zone 0");
  RailSection bad = base.section;
  bad.shear_stiffness = 0;
  z.rail_zones = {RailSectionZone{1.0, 3.0, bad}};
  rejects(z, "shear stiffness");
  z.rail_model = RailModel::euler_bernoulli;
  EXPECT_NO_THROW(Track{z});
}

}  // namespace
}  // namespace raildyn
