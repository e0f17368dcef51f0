// Probes of the forces in the track (issue 16): pad and ballast forces in the
// static equilibrium of the coupled model, the force channels of a run and
// their extremes in the summary, the refusals of the library.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "raildyn/core/error.hpp"
#include "raildyn/simulation/channels.hpp"
#include "raildyn/solver/static_equilibrium.hpp"
#include "raildyn/track/track_forces.hpp"

#include "../support/cases.hpp"

namespace raildyn {
namespace {

const std::vector<ProbeQuantity> kForces{ProbeQuantity::pad_force,        ProbeQuantity::ballast_force,
                                         ProbeQuantity::ballast_pressure, ProbeQuantity::bending_moment,
                                         ProbeQuantity::bending_stress,   ProbeQuantity::shear_force};

TEST(TrackForceProbes, ChannelNamesCarryTheSIUnit) {
  ProbeSpec p{"mid", ProbeTarget::rail, 3.0, kForces};
  EXPECT_EQ(channel_names({}, {p}),
            (std::vector<std::string>{"t_s", "mid_pad_force_N", "mid_ballast_force_N", "mid_ballast_pressure_Pa",
                                      "mid_bending_moment_N_m", "mid_bending_stress_Pa", "mid_shear_force_N"}));
}

TEST(TrackForceProbes, StaticPadAndBallastForcesSumToTheWheelLoads) {
  // Two wheels on a track with free rail ends: in the static equilibrium the
  // pad forces and the ballast forces each sum to the two contact forces.
  for (bool ballast_mass : {false, true}) {
    CaseSpec c = testing::diff_case(100 / 3.6, 1e-3);
    c.track = testing::diff_track_a(30, 6);
    c.track.left_end = c.track.right_end = RailEnd::free;
    if (ballast_mass)
      for (SupportSpec& s : c.track.supports) {
        s.ballast_mass = 400;
        s.subgrade = {8e7, 1e5};
      }
    c.vehicle.wheels = {testing::diff_wheel_b("w1", 0.0), testing::diff_wheel_b("w2", -2.5)};
    c.vehicle.position = 12.1;
    const CoupledModel m = assemble(c);
    const CoupledState s = static_equilibrium(m, 0.0);
    double pad = 0, ballast = 0;
    for (int i = 0; i < m.track.supports(); ++i) {
      pad += pad_force(m.track, i, s.track_u, s.track_v);
      ballast += ballast_force(m.track, i, s.track_u, s.track_v);
    }
    const double load = s.force.sum();
    EXPECT_NEAR(load, 2 * c.vehicle.wheels[0].static_load, 1e-9 * load);  // two wheels of load W each
    EXPECT_NEAR(pad, load, 1e-9 * load);
    EXPECT_NEAR(ballast, load, 1e-9 * load);
  }
}

CaseSpec probe_case(int every) {
  CaseSpec c = testing::diff_case(100 / 3.6, 3e-3);
  c.track = testing::diff_track_a(20, 6);
  for (SupportSpec& s : c.track.supports) s.bearing_area = 0.29;
  c.track.section.section_modulus = 3.35e-4;
  c.vehicle.position = 5.0;
  c.irregularities = {CosineDipSpec{0.1e-3, 0.04, 5.03}};
  std::vector<ProbeQuantity> q = kForces;
  q.push_back(ProbeQuantity::displacement);
  c.output.probes = {
      ProbeSpec{"wheel", ProbeTarget::rail, 5.0, q},
      ProbeSpec{"sl",
                ProbeTarget::sleeper,
                5.2,
                {ProbeQuantity::pad_force, ProbeQuantity::ballast_pressure, ProbeQuantity::acceleration}}};
  c.output.every = every;
  return c;
}

TEST(TrackForceProbes, RunRecordsFiniteForceChannelsAndTheirExtremesOverEveryStep) {
  const CaseSpec c = probe_case(1);
  testing::MemoryRecorder rec;
  const RunSummary s = run(c, &rec);
  ASSERT_EQ(rec.channels, channel_names({"w1"}, c.output.probes));
  ASSERT_EQ(s.probes.size(), 2u);
  ASSERT_EQ(s.probes[0].channels.size(), 7u);
  for (const ProbeSummary& p : s.probes)
    for (const ProbeChannelSummary& ch : p.channels) {
      const std::vector<double> col = rec.column(ch.channel);
      ASSERT_EQ(col.size(), static_cast<std::size_t>(s.steps + 1)) << ch.channel;
      for (double v : col) ASSERT_TRUE(std::isfinite(v)) << ch.channel;
      const auto [lo, hi] = std::minmax_element(col.begin(), col.end());
      EXPECT_EQ(ch.max, *hi) << ch.channel;
      EXPECT_EQ(ch.min, *lo) << ch.channel;
      EXPECT_DOUBLE_EQ(rec.column("t_s")[static_cast<std::size_t>(hi - col.begin())], ch.time_of_max);
      EXPECT_LT(ch.min, ch.max) << ch.channel;  // the dip moves everything
    }
  // Stress and pressure are the moment and force over W and A, at every step.
  const auto m = rec.column("wheel_bending_moment_N_m"), sigma = rec.column("wheel_bending_stress_Pa");
  const auto fb = rec.column("wheel_ballast_force_N"), pb = rec.column("wheel_ballast_pressure_Pa");
  for (std::size_t k = 0; k < m.size(); ++k) {
    EXPECT_DOUBLE_EQ(sigma[k], m[k] / 3.35e-4);
    EXPECT_DOUBLE_EQ(pb[k], fb[k] / 0.29);
  }
  // At t = 0 the wheel stands on the probe: the rail sags under it, with about
  // the moment of the Winkler beam P/(4β) (β from the support stiffness per
  // metre; discrete supports and shear make it differ by some per cent).
  const double k = 120e6 * 100e6 / 220e6 / 0.65, beta = std::pow(k / (4 * 6.4e6), 0.25);
  const double winkler = s.wheels[0].static_force / (4 * beta);
  EXPECT_NEAR(m.front(), winkler, 0.2 * winkler);
  RecordProperty("moment_under_wheel_over_winkler", std::to_string(m.front() / winkler));
  // Sleeper probe: its pad and ballast forces are those of the support nearest to x.
  EXPECT_GT(rec.column("sl_pad_force_N").front(), 0.1 * s.wheels[0].static_force);
}

TEST(TrackForceProbes, ExtremesUseTheStepsThatAreNotRecorded) {
  testing::MemoryRecorder all, some;
  const RunSummary a = run(probe_case(1), &all), b = run(probe_case(7), &some);
  ASSERT_EQ(a.probes.size(), b.probes.size());
  for (std::size_t p = 0; p < a.probes.size(); ++p)
    for (std::size_t q = 0; q < a.probes[p].channels.size(); ++q) {
      EXPECT_EQ(a.probes[p].channels[q].max, b.probes[p].channels[q].max);
      EXPECT_EQ(a.probes[p].channels[q].min, b.probes[p].channels[q].min);
    }
  EXPECT_LT(some.rows.size(), all.rows.size());
}

TEST(TrackForceProbes, ModalSchemeComputesTheDofsTheForceProbesRead) {
  CaseSpec c = probe_case(1);
  c.scheme.kind = Scheme::modal;
  c.scheme.modal_cutoff = 4000;
  testing::MemoryRecorder rec;
  const RunSummary s = run(c, &rec);
  for (const ProbeSummary& p : s.probes)
    for (const ProbeChannelSummary& ch : p.channels)
      for (double v : rec.column(ch.channel)) ASSERT_TRUE(std::isfinite(v)) << ch.channel;
}

TEST(TrackForceProbes, LibraryRefusesWhatAProbeQuantityNeeds) {
  CaseSpec c = probe_case(1);
  c.track.section.section_modulus = 0;
  EXPECT_THROW(TimeSeriesRow(c, assemble(c)), InputError);
  c = probe_case(1);
  for (SupportSpec& s : c.track.supports) s.bearing_area = 0;
  EXPECT_THROW(TimeSeriesRow(c, assemble(c)), InputError);
  c = probe_case(1);
  c.output.probes = {ProbeSpec{"sl", ProbeTarget::sleeper, 5.2, {ProbeQuantity::shear_force}}};
  try {
    const CoupledModel m = assemble(c);
    TimeSeriesRow row(c, m);
    ADD_FAILURE() << "accepted a rail force on a sleeper probe";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("shear_force is a quantity of the rail"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace raildyn
