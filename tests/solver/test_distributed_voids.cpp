// A void (hanging sleeper) under a beam sleeper on distributed ballast
// (docs/theory.md §1.12, track/sleeper_void.hpp): over the void's span the
// Winkler layer is unilateral with a clearance, sampled at the Gauss points
// of the sleeper elements; the linearised open void removes the layer there.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "../support/diff_track.hpp"
#include "raildyn/contact/hertz.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/solver/nonlinear_supports.hpp"
#include "raildyn/solver/static_equilibrium.hpp"
#include "raildyn/solver/time_integrator.hpp"
#include "raildyn/track/sleeper_void.hpp"

namespace raildyn {
namespace {

constexpr double kSeat = 1.5;            // rail seat spacing s [m]
constexpr double kLength = 2.6;          // sleeper length ℓ [m]
constexpr double kWinkler = 50e6;        // k_f [N/m²]
constexpr double kWinklerDamp = 40e3;    // c_f [N s/m²]
constexpr double kWheelMass = 900.0;     // per wheel [kg]
constexpr double kWheelsetRoll = 700.0;  // [kg m²]
constexpr double kLoad = 100e3;          // static load per wheel [N]
constexpr double kHertz = 9.3e10;        // C_H [N/m^1.5]
constexpr double kSpeed = 30.0, kStart = 9.0;
const std::vector<int> kUnderWheel = {12, 13, 14, 15, 16};  // sleepers around x = 9 m (0.65 m spacing)

/// Two rails on concrete beam sleepers (10 elements) on distributed ballast,
/// with ballast blocks of `blocks` kg per rail seat (0: on the ground).
TrackSpec beam_track(double blocks = 0) {
  TrackSpec t = raildyn::testing::two_rails_of(raildyn::testing::diff_track_a(30, 6), 95.0, kSeat);
  t.sleeper.model = SleeperModel::beam;
  t.sleeper.length = kLength;
  t.sleeper.bending_stiffness = 4e6;
  t.sleeper.shear_stiffness = 1.5e9;
  t.sleeper.mass_per_length = 110;
  t.sleeper.elements = 10;
  t.sleeper.distributed_ballast = true;
  t.sleeper.foundation = {kWinkler, kWinklerDamp};
  for (SupportSpec& s : t.supports) {
    s.ballast = Kelvin{};
    s.sleeper_mass = 110 * kLength;
    if (blocks > 0) {
      s.ballast_mass = blocks;
      s.subgrade = {80e6, 60e3};
    }
  }
  return t;
}

/// `t` with seat `rail` (0, 1; 2: both) of each sleeper in `sleepers` changed by `change`.
template <class F>
TrackSpec with_seats(TrackSpec t, const std::vector<int>& sleepers, int rail, F change) {
  for (int i : sleepers) {
    SupportSpec& s = t.supports[static_cast<std::size_t>(i)];
    if (!s.right_seat) s.right_seat = s.model();
    if (rail != 1) change(static_cast<SupportModel&>(s));
    if (rail != 0) change(*s.right_seat);
  }
  return t;
}

Eigen::MatrixXd dense(const Eigen::SparseMatrix<double>& a) { return Eigen::MatrixXd(a); }

/// The vector of sleeper i's DOFs for the sleeper moving as w(y) = a + b y,
/// θ = b (beam nodes), with its blocks (if any) fixed.
Eigen::VectorXd sleeper_motion(const Track& t, int i, double a, double b) {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(t.dofs());
  const std::vector<int>& d = t.sleeper_beam_dofs(i);
  const std::vector<double>& y = t.sleeper_nodes();
  for (std::size_t k = 0; k < y.size(); ++k) {
    u[d[2 * k]] = a + b * y[k];
    u[d[2 * k + 1]] = b;
  }
  return u;
}

// A void that covers nothing (length 0) is no void: the same matrices, bit
// for bit, and no nonlinear element — with a gap and linearised open alike.
TEST(DistributedVoids, VoidCoveringNothingIsNoVoid) {
  for (double blocks : {0.0, 150.0}) {
    const Track intact(beam_track(blocks));
    for (int mode = 0; mode < 2; ++mode) {
      const Track voided(with_seats(beam_track(blocks), {14}, 2, [&](SupportModel& s) {
        s.void_length = 0.0;
        if (mode == 0)
          s.ballast_gap = 2e-3;
        else
          s.void_unsupported = true;
      }));
      EXPECT_TRUE(nonlinear_elements(voided).empty());
      EXPECT_EQ((dense(voided.stiffness()) - dense(intact.stiffness())).cwiseAbs().maxCoeff(), 0.0);
      EXPECT_EQ((dense(voided.viscous_damping()) - dense(intact.viscous_damping())).cwiseAbs().maxCoeff(), 0.0);
      EXPECT_EQ((dense(voided.mass()) - dense(intact.mass())).cwiseAbs().maxCoeff(), 0.0);
    }
  }
}

// A full void under both seats of a sleeper, open (linearised, g > 0), is that
// sleeper's Winkler layer removed: the change of K is on its DOFs only, and
// against its rigid motions it is the layer's bounce stiffness k_f ℓ and roll
// stiffness k_f ℓ³/12 (closed form); C likewise with c_f; with blocks each
// block loses k_f ℓ/2. The Gauss samples of a void with a gap sum to the same
// matrix (so a closed void is the intact layer, an open one removes it).
TEST(DistributedVoids, FullVoidRemovesTheSleepersWinklerLayer) {
  for (double blocks : {0.0, 150.0}) {
    const Track intact(beam_track(blocks));
    const Track open(with_seats(beam_track(blocks), {14}, 2, [](SupportModel& s) { s.void_unsupported = true; }));
    const Eigen::MatrixXd dk = dense(intact.stiffness()) - dense(open.stiffness());
    const Eigen::MatrixXd dc = dense(intact.viscous_damping()) - dense(open.viscous_damping());
    EXPECT_EQ((dense(intact.mass()) - dense(open.mass())).cwiseAbs().maxCoeff(), 0.0);
    std::vector<int> own = intact.sleeper_beam_dofs(14);
    for (int r = 0; r < 2; ++r)
      if (intact.ballast_dof(14, r) >= 0) own.push_back(intact.ballast_dof(14, r));
    Eigen::MatrixXd rest = dk;
    for (int a : own)
      for (int b : own) rest(a, b) = 0;
    EXPECT_EQ(rest.cwiseAbs().maxCoeff(), 0.0) << "only sleeper 15's DOFs change";
    const Eigen::VectorXd bounce = sleeper_motion(intact, 14, 1.0, 0.0), roll = sleeper_motion(intact, 14, 0.0, 1.0);
    const double l = kLength;
    EXPECT_NEAR(bounce.dot(dk * bounce), kWinkler * l, 1e-9 * kWinkler * l);
    EXPECT_NEAR(roll.dot(dk * roll), kWinkler * l * l * l / 12, 1e-9 * kWinkler * l * l * l);
    EXPECT_NEAR(bounce.dot(dc * bounce), kWinklerDamp * l, 1e-9 * kWinklerDamp * l);
    EXPECT_NEAR(bounce.dot(dk * roll), 0.0, 1e-6 * kWinkler * l);
    for (int r = 0; r < 2; ++r) {
      const int b = intact.ballast_dof(14, r);
      if (b >= 0) {
        EXPECT_NEAR(dk(b, b), kWinkler * l / 2, 1e-9 * kWinkler * l);
      }
    }
    // The same void with a gap: the layer lumped on the span's nodes, one
    // one-sided spring per node (6 per half) whose Σ k_j b_j b_jᵀ is the
    // track's reference over the span (so an open void removes it exactly),
    // and which carries the sleeper's rigid translation as the layer does.
    const Track gapped(with_seats(beam_track(blocks), {14}, 2, [](SupportModel& s) { s.ballast_gap = 1e-3; }));
    const std::vector<NonlinearElement> el = nonlinear_elements(gapped);
    EXPECT_EQ(el.size(), 2u * 6u);
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(gapped.dofs(), gapped.dofs());
    for (const NonlinearElement& e : el) {
      Eigen::VectorXd b = Eigen::VectorXd::Zero(gapped.dofs());
      add_pattern(e, 1.0, b);
      sum += element_model(gapped, e).ballast.stiffness * b * b.transpose();
    }
    const Eigen::MatrixXd reference = dense(gapped.stiffness()) - dense(open.stiffness());
    EXPECT_LT((sum - reference).cwiseAbs().maxCoeff(), 1e-9 * reference.cwiseAbs().maxCoeff());
    EXPECT_NEAR(bounce.dot(reference * bounce), kWinkler * l, 1e-9 * kWinkler * l);
    // ∫ y² by the nodal lumping: above the exact ℓ³/12 by the mesh's h²/12-type error.
    EXPECT_NEAR(roll.dot(reference * roll), kWinkler * l * l * l / 12, 0.05 * kWinkler * l * l * l / 12);
  }
}

// A void of a given length centred under the right seat: the layer removed is
// k_f times the covered length (the span clipped to the seat's half), with
// element parts integrated exactly — a void of 0.5 m ends inside elements.
TEST(DistributedVoids, VoidLengthCoversPartOfTheHalf) {
  const Track intact(beam_track());
  for (double lv : {0.5, 1.0, 5.0}) {
    const Track open(with_seats(beam_track(), {14}, 1, [&](SupportModel& s) {
      s.void_unsupported = true;
      s.void_length = lv;
    }));
    const Eigen::MatrixXd dk = dense(intact.stiffness()) - dense(open.stiffness());
    const double from = std::max(0.0, 0.5 * kSeat - 0.5 * lv), to = std::min(0.5 * kLength, 0.5 * kSeat + 0.5 * lv);
    const Eigen::VectorXd bounce = sleeper_motion(intact, 14, 1.0, 0.0), roll = sleeper_motion(intact, 14, 0.0, 1.0);
    EXPECT_NEAR(bounce.dot(dk * bounce), kWinkler * (to - from), 1e-9 * kWinkler) << lv;
    // ∫ y² dy over the span: the layer's roll stiffness there.
    EXPECT_NEAR(roll.dot(dk * roll), kWinkler * (to * to * to - from * from * from) / 3, 1e-9 * kWinkler) << lv;
  }
}

Vehicle wheelset() {
  VehicleBuilder b;
  const BodyDofs ws = b.add_body("ws", 2 * kWheelMass, kWheelsetRoll, 2 * (kLoad - kWheelMass * kGravity));
  b.add_wheel("w1_left", 0.0, {{ws.bounce, 1.0}, {ws.pitch, -0.5 * kSeat}}, ws.bounce);
  b.add_wheel("w1_right", 0.0, {{ws.bounce, 1.0}, {ws.pitch, 0.5 * kSeat}}, ws.bounce);
  Vehicle v = b.build();
  v.wheels[1].rail = 1;
  return v;
}

CoupledModel model(const TrackSpec& t) {
  CoupledModel m{Track(t), wheelset(), {}, {}, kSpeed, kStart};
  m.hertz_coefficient.assign(m.wheels(), kHertz);
  return m;
}

double max_abs(const Eigen::VectorXd& v) { return v.cwiseAbs().maxCoeff(); }

/// max |w_a − w_b| over the rail nodes above the sleepers, relative to max |w_b|.
double rail_difference(const Track& t, const CoupledState& a, const CoupledState& b) {
  double diff = 0, scale = 0;
  for (int i = 0; i < t.supports(); ++i)
    for (int r = 0; r < 2; ++r) {
      const int d = t.support_rail_dof(i, r);
      diff = std::max(diff, std::abs(a.track_u[d] - b.track_u[d]));
      scale = std::max(scale, std::abs(b.track_u[d]));
    }
  return diff / scale;
}

// Statics of hanging sleepers (voids under the right seats of the sleepers
// around the wheelset): a gap wider than the deflection is the layer removed
// there (the linear track with void_unsupported) to round-off, a gap of 0 is
// the intact track to the lumping of the layer; an intermediate gap lies
// between, with some nodes touching and others not.
TEST(DistributedVoids, HangingSleepersInStatics) {
  for (double blocks : {0.0, 150.0}) {
    const CoupledState intact = static_equilibrium(model(beam_track(blocks)));
    const CoupledModel hm =
        model(with_seats(beam_track(blocks), kUnderWheel, 1, [](SupportModel& s) { s.void_unsupported = true; }));
    const CoupledState hanging = static_equilibrium(hm);
    const CoupledModel wide =
        model(with_seats(beam_track(blocks), kUnderWheel, 1, [](SupportModel& s) { s.ballast_gap = 10e-3; }));
    const CoupledState w = static_equilibrium(wide);
    EXPECT_LT(max_abs(w.track_u - hanging.track_u), 1e-9 * max_abs(hanging.track_u)) << blocks;
    const CoupledModel zero =
        model(with_seats(beam_track(blocks), kUnderWheel, 1, [](SupportModel& s) { s.ballast_gap = 0.0; }));
    const CoupledState z = static_equilibrium(zero);
    // Gap 0: the sleepers press on the layer everywhere (every node
    // compressed), so the one-sided springs are the lumped layer: the intact
    // track to the lumping over the five half sleepers (rail displacements
    // 0.21 %, 0.16 % with blocks, measured), the wheel forces unchanged.
    for (const NonlinearElement& e : nonlinear_elements(zero.track)) EXPECT_GT(element_compression(e, z.track_u), 0);
    EXPECT_LT(rail_difference(zero.track, z, intact), 5e-3) << blocks;
    EXPECT_NEAR(z.force[1], intact.force[1], 1e-6 * kLoad);
    // The void shows: the right wheel sinks further on the hanging sleepers.
    const int right = hm.track.support_rail_dof(14, 1);
    EXPECT_GT(hanging.track_u[right], 1.2 * intact.track_u[right]) << blocks;

    // An intermediate gap: half of the hanging sleeper's extra settlement.
    const double extra = hanging.track_u[right] - intact.track_u[right];
    const CoupledModel mid =
        model(with_seats(beam_track(blocks), kUnderWheel, 1, [&](SupportModel& s) { s.ballast_gap = 0.5 * extra; }));
    const CoupledState m = static_equilibrium(mid);
    EXPECT_GT(m.track_u[right], intact.track_u[right]) << blocks;
    EXPECT_LT(m.track_u[right], hanging.track_u[right]) << blocks;
    int touching = 0, open_points = 0;
    for (const NonlinearElement& e : nonlinear_elements(mid.track)) {
      const double d = element_compression(e, m.track_u), g = *element_model(mid.track, e).ballast_gap;
      (d >= g ? touching : open_points) += 1;
    }
    EXPECT_GT(touching, 0) << blocks;
    EXPECT_GT(open_points, 0) << blocks;
  }
}

Vehicle one_wheel() {
  VehicleBuilder b;
  const int w = b.add_mass("w1", kWheelMass, kLoad - kWheelMass * kGravity);
  b.add_wheel("w1", 0.0, w, w);
  return b.build();
}

// The point-ballast void in a limit: on a very stiff beam sleeper under a
// symmetric load the sleeper translates, Δ(y) is the same under the whole
// layer, and voids with gap g under both halves are the one-rail track's
// voids of the same gap on per-seat ballast k_f ℓ/2 ‖ c_f ℓ/2 (half the
// sleeper's mass). The gap is half the intact sleeper's settlement, so that
// the sleepers nearest the wheel close their voids and the others do not.
TEST(DistributedVoids, StiffSleeperIsThePointBallastVoidUnderASymmetricLoad) {
  TrackSpec one = raildyn::testing::diff_track_a(30, 6);
  for (SupportSpec& s : one.supports) {
    s.sleeper_mass = 0.5 * 110 * kLength;
    s.ballast = Kelvin{kWinkler * 0.5 * kLength, kWinklerDamp * 0.5 * kLength};
  }
  CoupledModel intact1{Track(one), one_wheel(), {}, {kHertz}, kSpeed, kStart};
  const double settle = static_equilibrium(intact1).track_u[intact1.track.sleeper_dof(14)];
  ASSERT_GT(settle, 0);
  const double gap = 0.5 * settle;
  TrackSpec one_void = one;
  for (int i : kUnderWheel) one_void.supports[static_cast<std::size_t>(i)].ballast_gap = gap;
  CoupledModel m1{Track(one_void), one_wheel(), {}, {kHertz}, kSpeed, kStart};
  const CoupledState s1 = static_equilibrium(m1);

  TrackSpec two = beam_track();
  two.sleeper.bending_stiffness = 1e13;
  two.sleeper.shear_stiffness = 1e15;
  const CoupledModel m2 = model(with_seats(two, kUnderWheel, 2, [&](SupportModel& s) { s.ballast_gap = gap; }));
  const CoupledState s2 = static_equilibrium(m2);
  int closed = 0, open = 0;
  for (int i : kUnderWheel) {
    const double z1 = s1.track_u[m1.track.sleeper_dof(i)];
    (z1 > gap ? closed : open) += 1;
    for (int r = 0; r < 2; ++r) {
      const double z2 = s2.track_u[m2.track.seat(i, r).dof[0]];
      EXPECT_NEAR(z2, z1, 1e-5 * settle) << "sleeper " << i + 1 << " rail " << r;
      const double w1 = s1.track_u[m1.track.support_rail_dof(i)], w2 = s2.track_u[m2.track.support_rail_dof(i, r)];
      EXPECT_NEAR(w2, w1, 1e-5 * std::abs(w1)) << "sleeper " << i + 1 << " rail " << r;
    }
  }
  EXPECT_GT(closed, 0);
  EXPECT_GT(open, 0);
  EXPECT_NEAR(s2.force[0], s1.force[0], 1e-6 * kLoad);
}

// The lumping of the layer under a closed void converges with the sleeper's
// mesh: the zero-gap void against the intact track on 10 and 40 sleeper
// elements, the difference falls by more than 4 (second order: 16 expected).
TEST(DistributedVoids, LumpedLayerUnderAClosedVoidConvergesWithTheMesh) {
  std::vector<double> diff;
  for (int elements : {10, 40}) {
    TrackSpec t = beam_track();
    t.sleeper.elements = elements;
    const CoupledState intact = static_equilibrium(model(t));
    const CoupledModel zero = model(with_seats(t, kUnderWheel, 1, [](SupportModel& s) { s.ballast_gap = 0.0; }));
    diff.push_back(rail_difference(zero.track, static_equilibrium(zero), intact));
  }
  std::printf("zero-gap void vs intact, rail displacement: %.3g (10 elements), %.3g (40)\n", diff[0], diff[1]);
  EXPECT_LT(diff[1], diff[0] / 4);
}

// In time: a gap the sleepers never close is the layer removed there
// (void_unsupported), to round-off, and differs from the intact track.
TEST(DistributedVoids, WideGapIsTheHangingSleeperInTime) {
  auto run = [](const TrackSpec& t) {
    CoupledModel m = model(t);
    IntegratorSettings s;
    s.time.time_step = 5e-5;
    auto integrator = make_integrator(m, s);
    integrator->start(static_equilibrium(m));
    std::vector<double> f;
    for (int k = 0; k < 300; ++k) {
      integrator->step();
      f.push_back(integrator->state().force[1]);
    }
    return f;
  };
  const auto fw = run(with_seats(beam_track(), kUnderWheel, 1, [](SupportModel& s) { s.ballast_gap = 10e-3; }));
  const auto fh = run(with_seats(beam_track(), kUnderWheel, 1, [](SupportModel& s) { s.void_unsupported = true; }));
  const auto fi = run(beam_track());
  double dh = 0, di = 0;
  for (std::size_t k = 0; k < fw.size(); ++k) {
    dh = std::max(dh, std::abs(fw[k] - fh[k]));
    di = std::max(di, std::abs(fw[k] - fi[k]));
  }
  EXPECT_LT(dh, 1e-8 * kLoad);
  EXPECT_GT(di, 1e-4 * kLoad);
}

// The unloaded linearisation: a gap > 0 hangs (the layer over the span
// removed), a gap of 0 is bonded (the intact layer).
TEST(DistributedVoids, LinearisedAboutTheUnloadedTrack) {
  const TrackSpec gapped = with_seats(beam_track(), {14}, 0, [](SupportModel& s) { s.ballast_gap = 1e-3; });
  const TrackSpec lin = linearised_track_spec(gapped);
  EXPECT_FALSE(lin.supports[14].model().ballast_gap.has_value());
  EXPECT_TRUE(lin.supports[14].model().void_unsupported);
  EXPECT_FALSE(lin.supports[14].seat_model(1).void_unsupported);
  const TrackSpec bonded =
      linearised_track_spec(with_seats(beam_track(), {14}, 0, [](SupportModel& s) { s.ballast_gap = 0.0; }));
  EXPECT_EQ((dense(Track(bonded).stiffness()) - dense(Track(beam_track()).stiffness())).cwiseAbs().maxCoeff(), 0.0);
}

// What the model refuses: a void length without distributed ballast, a
// negative length, a void on the Craig–Bampton-reduced sleeper.
TEST(DistributedVoids, RefusesWhatItCannotModel) {
  TrackSpec point = raildyn::testing::two_rails_of(raildyn::testing::diff_track_a(10, 6), 95.0, kSeat);
  point.supports[4].void_length = 0.5;
  point.supports[4].ballast_gap = 1e-3;
  EXPECT_THROW(Track{point}, InputError);
  EXPECT_THROW(Track{with_seats(beam_track(), {14}, 0,
                                [](SupportModel& s) {
                                  s.ballast_gap = 1e-3;
                                  s.void_length = -0.1;
                                })},
               InputError);
  TrackSpec reduced = with_seats(beam_track(), {14}, 0, [](SupportModel& s) { s.ballast_gap = 1e-3; });
  reduced.sleeper.reduction_frequency = 500;
  EXPECT_THROW(Track{reduced}, InputError);
}

}  // namespace
}  // namespace raildyn
