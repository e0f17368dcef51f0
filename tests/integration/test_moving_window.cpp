// The moving track window (simulation/window.hpp, docs/theory.md §6.2):
// (a) a windowed run equals a long fixed track within a tolerance that shrinks
// as the window grows; (b) the shift bookkeeping: on a smooth track the
// windowed run reaches the periodic steady state, with no jump at a shift;
// (c) the model size and the tabulated roughness do not depend on the distance;
// plus the DOF map of the shift on every support model and rail end.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../support/cases.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/io/case_reader.hpp"
#include "raildyn/io/result_writer.hpp"
#include "raildyn/simulation/case.hpp"
#include "raildyn/simulation/window.hpp"
#include "raildyn/track/absorbing_layer.hpp"

namespace raildyn {
namespace {

using testing::diff_track_a;
using testing::diff_wheel_b;
using testing::MemoryRecorder;

constexpr double kSpacing = 0.65;
constexpr double kWheelbase = 2.9;

/// Vehicle D (two model-B wheels 2.9 m apart) on track A of `bays` bays, at
/// speed v [m/s] for `distance` [m]; the leading wheel starts `back` metres
/// (plus the wheelbase) from the track's left end.
CaseSpec bogie(int bays, double back, double v, double distance, double dt) {
  CaseSpec c;
  c.track = diff_track_a(bays);
  c.vehicle.speed = v;
  c.vehicle.position = back + kWheelbase;
  c.vehicle.wheels = {diff_wheel_b("w1", 0.0), diff_wheel_b("w2", -kWheelbase)};
  c.contact.coefficient = 9.3e10;
  c.time.time_step = dt;
  c.duration = distance / v;
  return c;
}

/// ISO 3095 limit roughness 0.4 m … 20 mm (the content a 160 km/h run resolves) from x = 0.
RoughnessSpec iso_roughness() {
  RoughnessSpec r;
  r.source = "iso3095";
  r.spectrum = iso3095_limit_spectrum();
  r.wavelength_min = 0.02;
  r.wavelength_max = 0.4;
  r.per_band = 10;
  r.seed = 7;
  r.start = 0;
  r.end = 1e4;
  return r;
}

/// The window case: `bays` bays with equal margins behind the trailing wheel
/// and ahead of the leading wheel just before a shift.
CaseSpec windowed(int bays, double v, double distance, double dt) {
  const double margin = (bays * kSpacing - kWheelbase - kSpacing) / 2;
  CaseSpec c = bogie(bays, margin, v, distance, dt);
  c.window.moving = true;
  return c;
}

/// The same run on a fixed track long enough for all of it and 60 m ahead
/// (farther than any window's front end: the reference is not the truncated one).
CaseSpec long_fixed(const CaseSpec& w) {
  CaseSpec c = w;
  c.window.moving = false;
  const double reach = w.vehicle.position + w.vehicle.speed * w.duration + 60.0;
  c.track = diff_track_a(static_cast<int>(std::ceil(reach / kSpacing)));
  for (auto& irr : c.irregularities)
    if (auto* r = std::get_if<RoughnessSpec>(&irr)) r->end = std::min(r->end, c.track.length);
  return c;
}

struct Forces {
  std::vector<double> f1, f2;
  RunSummary sum;
};

Forces forces(const CaseSpec& c) {
  MemoryRecorder rec;
  Forces out;
  out.sum = run(c, &rec);
  out.f1 = rec.column("F_w1_N");
  out.f2 = rec.column("F_w2_N");
  return out;
}

double max_difference(const Forces& a, const Forces& b) {
  EXPECT_EQ(a.f1.size(), b.f1.size());
  double d = 0;
  for (std::size_t n = 0; n < std::min(a.f1.size(), b.f1.size()); ++n)
    d = std::max({d, std::abs(a.f1[n] - b.f1[n]), std::abs(a.f2[n] - b.f2[n])});
  return d;
}

double max_dynamic(const Forces& a) {
  double d = 0;
  for (std::size_t n = 0; n < a.f1.size(); ++n)
    d = std::max({d, std::abs(a.f1[n] - a.f1[0]), std::abs(a.f2[n] - a.f2[0])});
  return d;
}

// (a) Window vs long fixed track, random roughness, 160 km/h, 12 m travelled
// (18 shifts): the difference is the truncation of the window (waves reflected
// at its clamped ends, which move with the vehicle, instead of running away)
// and falls as the window grows (measured: 28 %, 6.6 %, 1.5 % of the dynamic
// force range for 12, 24, 48 bays; docs/validation.md).
TEST(MovingWindow, EqualsLongFixedTrackAndConvergesWithWindowLength) {
  const double v = 160 / 3.6, dt = 4e-5, distance = 12.0;
  std::vector<double> err;
  double dyn = 0;
  for (int bays : {12, 24, 48}) {
    CaseSpec w = windowed(bays, v, distance, dt);
    w.irregularities.push_back(iso_roughness());
    const Forces fw = forces(w);
    const Forces fl = forces(long_fixed(w));
    EXPECT_GE(fw.sum.window_shifts, 18);
    EXPECT_EQ(fl.sum.window_shifts, 0);
    dyn = max_dynamic(fl);
    err.push_back(max_difference(fw, fl));
    std::printf("window %d bays (%.2f m): max |F_window - F_long| = %.4g N (dynamic force range %.4g N)\n", bays,
                bays * kSpacing, err.back(), dyn);
  }
  EXPECT_GT(dyn, 5e3);  // the roughness does load the wheels
  EXPECT_GT(err[0], err[1]);
  EXPECT_GT(err[1], err[2]);
  EXPECT_LT(err[2], 0.03 * dyn);  // 31.2 m window (13.8 m margins): within 3 % of the dynamic force range
}

// (a') Absorbing window ends (docs/theory.md §1.11): the same 32-bay window
// with graded damping layers at both ends, clamped behind them, is closer to
// the long track than with plain clamped ends (measured 3.4 % → 2.1 % of the
// dynamic force range with a 2.26 m layer; docs/validation.md "Absorbing
// ends": the pinned–pinned waves, which decay at 0.5–1 dB/m, see the layer's
// onset too, which limits what any local absorber can do).
TEST(MovingWindow, AbsorbingEndsBringAShortWindowCloserToTheLongTrack) {
  const double v = 160 / 3.6, dt = 4e-5, distance = 12.0;
  CaseSpec w = windowed(32, v, distance, dt);
  w.irregularities.push_back(iso_roughness());
  const Forces fl = forces(long_fixed(w));
  const double clamped = max_difference(forces(w), fl);
  AbsorbingTarget target;
  target.spacing = kSpacing;
  w.track.absorbing = absorbing_layer_design(w.track.section, target);
  ASSERT_GT(w.track.absorbing.length, 2.0);
  const Forces fa = forces(w);
  EXPECT_GE(fa.sum.window_shifts, 18);
  const double absorbing = max_difference(fa, fl), dyn = max_dynamic(fl);
  std::printf("32-bay window: max |F_window - F_long| = %.4g N clamped, %.4g N absorbing (dynamic range %.4g N)\n",
              clamped, absorbing, dyn);
  EXPECT_LT(absorbing, 0.8 * clamped);
  EXPECT_LT(absorbing, 0.03 * dyn);
}

// (b) Smooth track, constant speed with a whole number of steps per bay: the
// windowed run settles into the periodic steady state (period = sleeper
// passing, one shift per period) and the shift causes no jump.
TEST(MovingWindow, SmoothTrackGivesPeriodicSteadyStateAcrossShifts) {
  const double dt = 4e-5;
  const int per_bay = 300;
  const double v = kSpacing / (per_bay * dt);  // 54.2 m/s, exactly one bay in 300 steps
  CaseSpec w = windowed(24, v, 40 * kSpacing, dt);
  const Forces fw = forces(w);
  EXPECT_EQ(fw.sum.window_shifts, 40);
  const auto js = summary_json(fw.sum, w, {}, "")["solver"];
  EXPECT_EQ(js["window"], "moving");
  EXPECT_EQ(js["window_shifts"], 40);
  const std::size_t n = fw.f1.size();
  ASSERT_EQ(n, 40u * per_bay + 1);
  // The last 5 periods repeat (the start transient has died out).
  double periodic = 0, swing = 0;
  for (std::size_t k = n - 5 * per_bay; k + per_bay < n; ++k) {
    periodic = std::max({periodic, std::abs(fw.f1[k + per_bay] - fw.f1[k]), std::abs(fw.f2[k + per_bay] - fw.f2[k])});
    swing = std::max(swing, std::abs(fw.f1[k] - fw.f1[n - 1]));
  }
  std::printf("periodic steady state: max |F(t + T) - F(t)| = %.3g N, sleeper-passing swing %.3g N\n", periodic, swing);
  EXPECT_GT(swing, 50.0);             // the parametric excitation is there …
  EXPECT_LT(periodic, 1e-3 * swing);  // … and repeats from bay to bay
  // No jump at a shift (steps k·300 → k·300 + 1): the step change there is no
  // larger than the largest step change elsewhere in the period.
  double at_shift = 0, elsewhere = 0;
  for (std::size_t k = n - 5 * per_bay; k + 1 < n; ++k) {
    const double d = std::abs(fw.f1[k + 1] - fw.f1[k]);
    (k % per_bay == 0 ? at_shift : elsewhere) = std::max(k % per_bay == 0 ? at_shift : elsewhere, d);
  }
  EXPECT_LE(at_shift, elsewhere);
  // And it is the long track's steady state.
  const Forces fl = forces(long_fixed(w));
  double diff = 0;
  for (std::size_t k = n - 5 * per_bay; k < n; ++k) diff = std::max(diff, std::abs(fw.f1[k] - fl.f1[k]));
  std::printf("periodic steady state vs long track: %.3g N\n", diff);
  EXPECT_LT(diff, 0.05 * swing);
}

// (c) Bounded memory: the model (track DOFs) and the roughness tabulated at
// once do not depend on the distance; a fixed track would tabulate it all.
TEST(MovingWindow, ModelSizeAndRoughnessTableDoNotGrowWithDistance) {
  const double v = 160 / 3.6, dt = 1e-4;
  std::vector<RunSummary> s;
  for (double distance : {5.0, 20.0}) {
    CaseSpec w = windowed(16, v, distance, dt);
    w.irregularities.push_back(iso_roughness());
    s.push_back(run(w, nullptr));
  }
  EXPECT_EQ(s[0].track_dofs, s[1].track_dofs);
  EXPECT_EQ(s[0].dofs, s[1].dofs);
  EXPECT_GT(s[1].window_shifts, 3 * s[0].window_shifts);
  EXPECT_GT(s[0].window_roughness_points, 0);
  EXPECT_EQ(s[0].window_roughness_points, s[1].window_roughness_points);
  // Assembly for 1 km tabulates nothing yet (chunks come with the wheels).
  CaseSpec km = windowed(16, v, 1000.0, dt);
  km.irregularities.push_back(iso_roughness());
  const CoupledModel m = assemble(km);
  EXPECT_EQ(m.track.dofs(), s[0].track_dofs);
  ASSERT_EQ(m.excitation.rail.size(), 1u);
  const auto* r = dynamic_cast<const SlidingRoughness*>(m.excitation.rail[0].get());
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->grid_points(), 0u);
  // The same function as the fixed track's Roughness (table or direct sum).
  const RoughnessSpec& rs = iso_roughness();
  const auto comps =
      roughness_components(roughness_band_levels(rs.spectrum, 0, rs.wavelength_min, rs.wavelength_max), 10, 7);
  r->cover(500.0, 503.0);
  for (double x : {499.0, 500.0, 501.234, 502.999, 503.5})
    EXPECT_NEAR(r->depth(x), roughness_sum(comps, x), 1e-4 * 1e-6) << x;
}

/// A smooth "displacement" field of the DOFs' physical positions: shifting by
/// k bays must give every DOF the value of the point k·L ahead.
TEST(MovingWindow, ShiftMapsEachDofToTheSamePointKBaysAhead) {
  for (RailEnd end : {RailEnd::clamped, RailEnd::pinned, RailEnd::free})
    for (int k : {1, 3}) {
      TrackSpec ts = diff_track_a(10, 4);
      SupportSpec& p = ts.supports.front();
      p.pad_model = PadModel::three_parameter;
      p.pad_series_stiffness = 240e6;
      p.ballast_model = BallastModel::four_parameter;
      p.ballast_lower = {150e6, 190e3};
      p.ballast_mass = 300;
      p.subgrade = {100e6, 50e3};
      p.ballast_shear = {7e7, 4e4};
      for (SupportSpec& q : ts.supports) {
        const double x = q.position;
        q = p;
        q.position = x;
      }
      ts.left_end = ts.right_end = end;
      const Track t(ts);
      const TrackWindow w(t, k);
      EXPECT_DOUBLE_EQ(w.shift_length(), k * kSpacing);
      // Field: rail w = f(x), θ = f'(x); support s DOFs: f(x_s) + 10·(kind).
      auto f = [](double x) { return std::sin(0.7 * x) + 0.1 * x; };
      auto df = [](double x) { return 0.7 * std::cos(0.7 * x) + 0.1; };
      auto field = [&](double shift) {
        Eigen::VectorXd u = Eigen::VectorXd::Zero(t.dofs());
        for (std::size_t i = 0; i < t.nodes().size(); ++i) {
          const double x = t.nodes()[i] + shift;
          const RailInterpolation r = t.rail_at(t.nodes()[i]);
          const int o = i + 1 < t.nodes().size() ? 0 : 2;
          if (r.dofs[o] >= 0) u[r.dofs[o]] = f(x);
          if (r.dofs[o + 1] >= 0) u[r.dofs[o + 1]] = df(x);
        }
        for (int s = 0; s < t.supports(); ++s) {
          const double x = ts.supports[s].position + shift;
          u[t.pad_node_dof(s)] = f(x) + 10;
          u[t.sleeper_dof(s)] = f(x) + 20;
          u[t.ballast_node_dof(s)] = f(x) + 30;
          u[t.ballast_dof(s)] = f(x) + 40;
        }
        return u;
      };
      CoupledState st;
      st.track_u = field(0);
      st.track_v = 2 * st.track_u;
      st.track_a = 3 * st.track_u;
      w.shift(st);
      const Eigen::VectorXd want = field(k * kSpacing);
      for (int i = 0; i < t.dofs(); ++i) {
        const double expect = w.source()[i] >= 0 ? want[i] : 0.0;
        EXPECT_NEAR(st.track_u[i], expect, 1e-12) << "dof " << i << " k " << k;
        EXPECT_NEAR(st.track_a[i], 3 * expect, 1e-12) << "dof " << i;
      }
      // Only the k bays entering at the front (and the constrained end image) start at rest.
      const int per_bay = 2 * 4 + 4;  // rail nodes (w, θ) + pad node, sleeper, ballast node, ballast mass
      EXPECT_GE(w.carried_dofs(), t.dofs() - (k + 1) * per_bay);
      EXPECT_LT(w.carried_dofs(), t.dofs());
    }
}

TEST(MovingWindow, RejectsTracksThatAreNotPeriodic) {
  TrackSpec odd = diff_track_a(10, 5);
  EXPECT_THROW(TrackWindow(Track(odd), 1), InputError);
  TrackSpec probe = diff_track_a(10, 6);
  probe.extra_nodes = {3.1};
  EXPECT_THROW(TrackWindow(Track(probe), 1), InputError);
  TrackSpec varied = diff_track_a(10, 6);
  varied.supports[4].sleeper_mass = 150;
  EXPECT_THROW(TrackWindow(Track(varied), 1), InputError);
  EXPECT_THROW(TrackWindow(Track(diff_track_a(10, 6)), 9), InputError);  // too short to move 9 bays
  EXPECT_NO_THROW(TrackWindow(Track(diff_track_a(10, 6)), 8));
  // A run with a probe at a fixed x, and a window too short for the vehicle.
  CaseSpec c = windowed(16, 40, 5, 1e-4);
  c.output.probes.push_back(ProbeSpec{"p", ProbeTarget::sleeper, 3.0, {ProbeQuantity::displacement}});
  EXPECT_THROW(run(c, nullptr), InputError);
  CaseSpec tight = windowed(16, 40, 5, 1e-4);
  tight.vehicle.position = 16 * kSpacing - 0.5;
  EXPECT_THROW(run(tight, nullptr), InputError);
}

// The reader: the 1 km bench case loads (distance > track length, unbounded
// roughness); what breaks the window is an input error naming the key.
TEST(MovingWindow, ReaderAcceptsLongRunsAndRejectsWhatBreaksTheWindow) {
  const std::string file = RAILDYN_SOURCE_DIR "/bench/cases/long_run_1km.toml";
  const LoadedCase lc = load_case(file);
  EXPECT_TRUE(lc.spec.window.moving);
  EXPECT_EQ(lc.spec.window.shift, 1);
  EXPECT_NEAR(lc.spec.duration * lc.spec.vehicle.speed, 1000.0, 1e-9);
  EXPECT_EQ(lc.effective["irregularity"][0]["end"], "inf");
  auto error_of = [&](const std::vector<std::string>& set) {
    try {
      load_case(file, set);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of({"track.elements_per_bay=5"}).find("solver.window"), std::string::npos);
  EXPECT_NE(error_of({"solver.window_shift=39"}).find("too short"), std::string::npos);
  EXPECT_NE(error_of({"vehicle.position=\"25.5 m\""}).find("before the window moves"), std::string::npos);
  EXPECT_NE(error_of({"solver.window=\"fixed\""}).find("solver.window_shift = 1: is only used with"),
            std::string::npos);
  EXPECT_NE(error_of({"output.probe=[{name = \"p\", x = \"3 m\"}]"}).find("probes at a fixed x"), std::string::npos);
  EXPECT_NE(error_of({"solver.window=\"sliding\""}).find("solver.window"), std::string::npos);
}

}  // namespace
}  // namespace raildyn
