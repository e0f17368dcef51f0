// Forces in the track as output (track_forces.hpp, docs/theory.md §8.1):
// pad and ballast forces in statics, the rail's bending moment and shear force
// against closed forms, their convergence with the mesh.
#include <gtest/gtest.h>

#include <Eigen/SparseLU>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "raildyn/core/error.hpp"
#include "raildyn/track/track_forces.hpp"

namespace raildyn {
namespace {

constexpr double kEI = 6.42e6, kGA = 2.5e8;  // UIC60-like rail [N m^2], [N]

RailSection rail(RailModel model) {
  RailSection s;
  s.bending_stiffness = kEI;
  s.mass_per_length = 60.0;
  s.shear_stiffness = model == RailModel::timoshenko ? kGA : 0.0;
  s.rotary_inertia = model == RailModel::timoshenko ? 0.24 : 0.0;
  return s;
}

SupportSpec kelvin_support() {
  SupportSpec s;
  s.pad = {1.2e8, 1e4};
  s.sleeper_mass = 150;
  s.ballast = {6e7, 5e4};
  return s;
}

// Static displacements K u = f under downward point forces P_j at x_j.
Eigen::VectorXd solve_static(const Track& t, const std::vector<double>& x, const std::vector<double>& p) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(t.dofs());
  for (std::size_t j = 0; j < x.size(); ++j) {
    const RailInterpolation at = t.rail_at(x[j]);
    for (int k = 0; k < 4; ++k)
      if (at.dofs[k] >= 0) f[at.dofs[k]] += at.w[k] * p[j];
  }
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(t.stiffness());
  EXPECT_EQ(lu.info(), Eigen::Success);
  return lu.solve(f);
}

std::vector<RailPointForce> point_forces(const Track& t, const std::vector<double>& x, const std::vector<double>& p) {
  std::vector<RailPointForce> out;
  for (std::size_t j = 0; j < x.size(); ++j) out.push_back({t.rail_at(x[j]), p[j]});
  return out;
}

TrackSpec free_track(RailModel model, const SupportSpec& s, int bays = 12, double spacing = 0.6) {
  TrackSpec t;
  t.rail_model = model;
  t.section = rail(model);
  t.length = bays * spacing;
  t.supports = uniform_supports(bays, spacing, s);
  t.left_end = t.right_end = RailEnd::free;  // the supports carry everything
  return t;
}

struct Sums {
  double pad = 0, ballast = 0;
};
Sums support_sums(const Track& t, const Eigen::VectorXd& u) {
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(u.size());
  Sums s;
  for (int i = 0; i < t.supports(); ++i) {
    s.pad += pad_force(t, i, u, v);
    s.ballast += ballast_force(t, i, u, v);
  }
  return s;
}

TEST(TrackForces, PadAndBallastForcesSumToTheLoadsInStatics) {
  // Two wheels, one between nodes, one over a sleeper; free rail ends: the
  // supports carry the whole load, Σ pad forces = Σ ballast forces = ΣP.
  const std::vector<double> x{2.345, 4.5}, p{98e3, 71e3};
  SupportSpec with_mass = kelvin_support();
  with_mass.ballast_mass = 300;
  with_mass.subgrade = {9e7, 1e5};
  SupportSpec b_model = kelvin_support();
  b_model.pad_model = PadModel::three_parameter;
  b_model.pad_series_stiffness = 5e8;
  b_model.ballast_model = BallastModel::four_parameter;
  b_model.ballast_lower = {2e8, 1e5};
  for (RailModel m : {RailModel::timoshenko, RailModel::euler_bernoulli})
    for (const SupportSpec& s : {kelvin_support(), with_mass, b_model}) {
      const Track t(free_track(m, s));
      const Sums sum = support_sums(t, solve_static(t, x, p));
      EXPECT_NEAR(sum.pad, p[0] + p[1], 1e-9 * (p[0] + p[1]));
      EXPECT_NEAR(sum.ballast, p[0] + p[1], 1e-9 * (p[0] + p[1]));
    }
}

TEST(TrackForces, ThreeParameterPadAndFourParameterBallastEqualKelvinOfSameStaticStiffness) {
  // k_p1 k_p2 / (k_p1 + k_p2) = k_p and k_b1 k_b2 / (k_b1 + k_b2) = k_b: the
  // same static track, so every support carries the same force.
  const SupportSpec kelvin = kelvin_support();
  SupportSpec b = kelvin;
  b.pad_model = PadModel::three_parameter;
  b.pad.stiffness = 2.4e8;
  b.pad_series_stiffness = 2.4e8;  // series: 1.2e8
  b.ballast_model = BallastModel::four_parameter;
  b.ballast.stiffness = 1.5e8;
  b.ballast_lower = {1e8, 2e4};  // series: 6e7
  ASSERT_DOUBLE_EQ(pad_static_stiffness(b), kelvin.pad.stiffness);
  ASSERT_DOUBLE_EQ(ballast_static_stiffness(b), kelvin.ballast.stiffness);
  const std::vector<double> x{3.17}, p{100e3};
  const Track ta(free_track(RailModel::timoshenko, kelvin)), tb(free_track(RailModel::timoshenko, b));
  const Eigen::VectorXd ua = solve_static(ta, x, p), ub = solve_static(tb, x, p);
  const Eigen::VectorXd va = Eigen::VectorXd::Zero(ua.size()), vb = Eigen::VectorXd::Zero(ub.size());
  double peak = 0;
  for (int i = 0; i < ta.supports(); ++i) {
    const double fa = pad_force(ta, i, ua, va), fb = pad_force(tb, i, ub, vb);
    EXPECT_NEAR(fb, fa, 1e-9 * p[0]) << "support " << i;
    EXPECT_NEAR(ballast_force(tb, i, ub, vb), ballast_force(ta, i, ua, va), 1e-9 * p[0]) << "support " << i;
    peak = std::max(peak, fa);
  }
  EXPECT_GT(peak, 0.3 * p[0]);  // the test sees real forces
}

TEST(TrackForces, ForceLawsOfKelvinTableBilinearAndVoidFromTheState) {
  // One support, state set by hand: Δ_pad = 1 mm at 0.1 m/s, Δ_ballast = 0.6 mm at 0.05 m/s.
  SupportSpec s = kelvin_support();
  auto eval = [](const SupportSpec& sup) {
    TrackSpec spec = free_track(RailModel::timoshenko, sup, 1, 0.6);
    spec.left_end = spec.right_end = RailEnd::clamped;
    const Track t(spec);
    Eigen::VectorXd u = Eigen::VectorXd::Zero(t.dofs()), v = u;
    u[t.support_rail_dof(0)] = 1.6e-3;
    v[t.support_rail_dof(0)] = 0.15;
    u[t.sleeper_dof(0)] = 0.6e-3;
    v[t.sleeper_dof(0)] = 0.05;
    return std::array<double, 2>{pad_force(t, 0, u, v), ballast_force(t, 0, u, v)};
  };
  auto f = eval(s);
  EXPECT_NEAR(f[0], 1.2e8 * 1e-3 + 1e4 * 0.1, 1e-6);
  EXPECT_NEAR(f[1], 6e7 * 0.6e-3 + 5e4 * 0.05, 1e-6);
  s.pad_model = PadModel::bilinear;
  s.pad_knee = 0.4e-3;
  s.pad_upper_stiffness = 3e8;
  f = eval(s);
  EXPECT_NEAR(f[0], 1.2e8 * 1e-3 + (3e8 - 1.2e8) * 0.6e-3 + 1e4 * 0.1, 1e-6);
  s.ballast_gap = 0.2e-3;  // touching: k_b (Δ − g) + c_b Δ̇
  f = eval(s);
  EXPECT_NEAR(f[1], 6e7 * 0.4e-3 + 5e4 * 0.05, 1e-6);
  s.ballast_gap = 1e-3;  // hanging: no force
  EXPECT_EQ(eval(s)[1], 0.0);
  s = kelvin_support();
  s.pad_model = PadModel::table;
  s.pad_curve = {{{0, 0}, {0.5e-3, 5e4}, {1.5e-3, 2.5e5}}};  // slopes 1e8, 2e8
  s.pad.stiffness = 1e8;
  EXPECT_NEAR(eval(s)[0], 5e4 + 2e8 * 0.5e-3 + 1e4 * 0.1, 1e-6);
}

TEST(TrackForces, BallastPressureNeedsTheBearingAreaAndIsForcePerArea) {
  SupportSpec s = kelvin_support();
  const Track bare(free_track(RailModel::timoshenko, s, 4));
  const std::vector<double> x{1.1}, p{1e5};
  const Eigen::VectorXd u = solve_static(bare, x, p), v = Eigen::VectorXd::Zero(u.size());
  EXPECT_THROW(ballast_pressure(bare, 1, u, v), InputError);
  s.bearing_area = 0.27;
  const Track t(free_track(RailModel::timoshenko, s, 4));
  const Eigen::VectorXd ut = solve_static(t, x, p);
  EXPECT_DOUBLE_EQ(ballast_pressure(t, 1, ut, v), ballast_force(t, 1, ut, v) / 0.27);
  EXPECT_GT(ballast_pressure(t, 1, ut, v), 1e5);  // ~ 40 kN on 0.27 m²
}

// --- Bending moment and shear force -----------------------------------------

// Pinned span [0, L] with one support (pad + ballast in series) at L/2 and a
// point force P at a: statically indeterminate once, closed form by
// superposition of the simply supported beam's influence functions (bending
// and shear deflection), the support reaction R from compatibility.
struct PinnedSpan {
  double L, a, P, k, ei, ga;  // ga = 0: Euler–Bernoulli

  // Deflection at x under a unit force at s of the simply supported beam.
  double delta(double x, double s) const {
    const double lo = std::min(x, s), hi = std::max(x, s);
    const double bend = lo * (L - hi) * (2 * L * hi - hi * hi - lo * lo) / (6 * ei * L);
    return bend + (ga > 0 ? lo * (L - hi) / (L * ga) : 0.0);
  }
  double reaction() const {
    const double c = L / 2;
    return P * delta(c, a) / (delta(c, c) + 1 / k);
  }
  // Simply supported beam: moment and shear at x under F at s (Q = dM/dx, x⁺ at x = s).
  static double m_ss(double x, double s, double f, double l) {
    return x < s ? f * (l - s) * x / l : f * s * (l - x) / l;
  }
  static double q_ss(double x, double s, double f, double l) { return x < s ? f * (l - s) / l : -f * s / l; }
  double moment(double x) const { return m_ss(x, a, P, L) - m_ss(x, L / 2, reaction(), L); }
  double shear(double x) const { return q_ss(x, a, P, L) - q_ss(x, L / 2, reaction(), L); }
};

TrackSpec pinned_span(RailModel model, double length, int elements_per_bay) {
  TrackSpec t;
  t.rail_model = model;
  t.section = rail(model);
  t.length = length;
  SupportSpec s = kelvin_support();
  s.position = length / 2;
  t.supports = {s};
  t.left_end = t.right_end = RailEnd::pinned;
  t.elements_per_bay = elements_per_bay;
  return t;
}

TEST(TrackForces, BendingMomentAndShearMatchTheClosedFormOfAPinnedSpanExactly) {
  // With the in-element correction the FE section forces are exact for any
  // mesh and any load position (statics); checked at many x, both rails.
  for (RailModel m : {RailModel::euler_bernoulli, RailModel::timoshenko})
    for (int n : {2, 6, 20}) {
      const double L = 2.4, a = 0.7137;
      const Track t(pinned_span(m, L, n));
      const PinnedSpan ref{L, a, 1e5, 1.2e8 * 6e7 / (1.2e8 + 6e7), kEI, m == RailModel::timoshenko ? kGA : 0.0};
      const Eigen::VectorXd u = solve_static(t, {a}, {ref.P});
      const auto forces = point_forces(t, {a}, {ref.P});
      const double scale = ref.P * L / 4;
      for (int k = 0; k <= 97; ++k) {
        const double x = L * k / 97;
        const BeamSectionForces f = rail_section_forces(t, t.rail_at(x), u, forces);
        EXPECT_NEAR(f.moment, ref.moment(x), 1e-9 * scale) << "x = " << x << ", n = " << n;
        EXPECT_NEAR(f.shear, ref.shear(x), 1e-9 * ref.P) << "x = " << x << ", n = " << n;
      }
      const BeamSectionForces under = rail_section_forces(t, t.rail_at(a), u, forces);
      EXPECT_NEAR(under.moment, ref.moment(a), 1e-9 * scale);
      EXPECT_GT(under.moment, 0.1 * scale);  // sagging under the wheel is positive
    }
}

TEST(TrackForces, MomentFromShapeFunctionsAloneConvergesAsTheLoadedElementShrinks) {
  // Without the in-element correction the moment is linear in the loaded
  // element: under the force it misses exactly the clamped element's moment
  // 2 P a² b² / ℓ³ (Euler–Bernoulli, a, b the force's distances to the
  // nodes) ≤ P ℓ / 8, so the error is O(ℓ) = O(1/elements_per_bay); with a
  // node at the force it is exact.
  const double L = 2.4, a = 0.7137, P = 1e5;
  const PinnedSpan ref{L, a, P, 1.2e8 * 6e7 / (1.2e8 + 6e7), kEI, 0.0};
  double previous = std::numeric_limits<double>::infinity();
  for (int n : {2, 4, 8, 16, 32, 64, 128}) {
    const Track t(pinned_span(RailModel::euler_bernoulli, L, n));
    const Eigen::VectorXd u = solve_static(t, {a}, {P});
    const RailInterpolation at = t.rail_at(a);
    const double l = t.element_length(at.element), ea = at.xi * l, eb = l - ea;
    const double err = ref.moment(a) - rail_section_forces(t, at, u).moment;
    EXPECT_NEAR(err, 2 * P * ea * ea * eb * eb / (l * l * l), 1e-9 * P * L) << "n = " << n;
    EXPECT_LE(err, P * l / 8 * (1 + 1e-12));
    RecordProperty("moment_error_over_exact_n" + std::to_string(n), std::to_string(err / ref.moment(a)));
    EXPECT_LE(P * l / 8, 0.51 * previous);  // the bound halves with n
    previous = P * l / 8;
  }
  EXPECT_LT(previous / ref.moment(a), 0.05);
  // A node at the force: the shape functions alone are exact.
  TrackSpec spec = pinned_span(RailModel::timoshenko, L, 4);
  spec.extra_nodes = {a};
  const Track t(spec);
  const PinnedSpan tref{L, a, P, ref.k, kEI, kGA};
  const Eigen::VectorXd u = solve_static(t, {a}, {P});
  EXPECT_NEAR(rail_section_forces(t, t.rail_at(a), u).moment, tref.moment(a), 1e-9 * P * L);
}

TEST(TrackForces, ShearForceDropsByTheLoadUnderAPointForce) {
  for (RailModel m : {RailModel::euler_bernoulli, RailModel::timoshenko}) {
    const double L = 2.4, a = 0.7137, P = 1e5;
    const Track t(pinned_span(m, L, 6));
    const Eigen::VectorXd u = solve_static(t, {a}, {P});
    const auto forces = point_forces(t, {a}, {P});
    const double before = rail_section_forces(t, t.rail_at(a - 1e-7), u, forces).shear;
    const double after = rail_section_forces(t, t.rail_at(a), u, forces).shear;  // x⁺ at the force
    EXPECT_NEAR(after - before, -P, 1e-6 * P);
    // At a support node Q jumps by the pad force (rail_at takes the element to the right).
    const Eigen::VectorXd v = Eigen::VectorXd::Zero(u.size());
    const double c = L / 2;
    const double left = rail_section_forces(t, t.rail_at(c - 1e-9), u, forces).shear;
    const double right = rail_section_forces(t, t.rail_at(c), u, forces).shear;
    EXPECT_NEAR(right - left, pad_force(t, 0, u, v), 1e-6 * P);
  }
}

TEST(TrackForces, TimoshenkoShearFromShearStrainEqualsMinusEIThetaSecondDerivative) {
  // κGA (w' − θ) = −EI θ'' holds inside an IIE element for any nodal values
  // (the shape functions solve the homogeneous static beam).
  const double l = 0.1, phi = shear_parameter(rail(RailModel::timoshenko), l);
  const Eigen::Vector4d q(1e-3, -2e-3, 0.4e-3, 5e-3);
  for (double xi : {0.0, 0.3, 1.0}) {
    const BeamShape n = beam_shape(xi, l, phi), d1 = beam_shape_dx(xi, l, phi), d2 = beam_shape_dx2(xi, l, phi);
    EXPECT_NEAR(kGA * (d1.w - n.theta).dot(q), -kEI * d2.theta.dot(q),
                1e-8 * kEI * d2.theta.cwiseAbs().dot(q.cwiseAbs()));
  }
}

TEST(TrackForces, MomentOnCloselySpacedSupportsApproachesTheWinklerBeam) {
  // Euler–Bernoulli rail on supports a apart, k per support = k_w a: with βa
  // → 0 the moment tends to the Winkler beam's M = P/(4β) e^{−βx}(cos βx −
  // sin βx); the error of the discrete supports is O((βa)²).
  const double kw = 1e8, P = 1e5, beta = std::pow(kw / (4 * kEI), 0.25);
  double previous = 1;
  for (double spacing : {0.1, 0.05, 0.025}) {
    const int bays = static_cast<int>(std::lround(24.0 / spacing)) | 1;  // odd: a sleeper in the middle
    SupportSpec s = kelvin_support();
    s.pad = {kw * spacing * 1e4, 0};  // pad and ballast in series: exactly k_w a
    s.ballast = {1.0 / (1.0 / (kw * spacing) - 1.0 / s.pad.stiffness), 0};
    TrackSpec spec = free_track(RailModel::euler_bernoulli, s, bays, spacing);
    spec.elements_per_bay = 2;
    const Track t(spec);
    const double x0 = spec.length / 2;
    const Eigen::VectorXd u = solve_static(t, {x0}, {P});
    double worst = 0;
    for (double x : {0.0, 0.5 / beta, 1.0 / beta, 2.0 / beta}) {
      const double exact = P / (4 * beta) * std::exp(-beta * x) * (std::cos(beta * x) - std::sin(beta * x));
      worst = std::max(worst, std::abs(rail_section_forces(t, t.rail_at(x0 + x), u).moment - exact));
    }
    const double rel = worst / (P / (4 * beta));
    RecordProperty("rel_error_beta_a_" + std::to_string(beta * spacing), std::to_string(rel));
    EXPECT_LT(rel, 2 * (beta * spacing) * (beta * spacing)) << "spacing " << spacing;
    EXPECT_LT(rel, 0.3 * previous);  // ~ a²: a quarter per halving
    previous = rel;
  }
}

TEST(TrackForces, BendingStressIsMomentOverSectionModulusAndNeedsIt) {
  TrackSpec spec = pinned_span(RailModel::timoshenko, 2.4, 6);
  const Track bare(spec);
  const Eigen::VectorXd u0 = solve_static(bare, {0.7}, {1e5});
  EXPECT_THROW(bending_stress(bare, bare.rail_at(0.7), u0), InputError);
  spec.section.section_modulus = 3.35e-4;  // UIC60 foot
  const Track t(spec);
  const Eigen::VectorXd u = solve_static(t, {0.7}, {1e5});
  const auto forces = point_forces(t, {0.7}, {1e5});
  EXPECT_DOUBLE_EQ(bending_stress(t, t.rail_at(0.7), u, forces),
                   rail_section_forces(t, t.rail_at(0.7), u, forces).moment / 3.35e-4);
}

}  // namespace
}  // namespace raildyn
