// The units split out of simulation/run.cpp: the channel-name table
// (simulation/channels.hpp), the force history and impact onset of the
// post-processing (simulation/postprocess.hpp), and that a run's recorder
// receives exactly the names of channel_names().

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "raildyn/simulation/channels.hpp"
#include "raildyn/simulation/postprocess.hpp"

#include "../support/cases.hpp"

namespace {

using namespace raildyn;

TEST(Channels, NamesInColumnOrderWithUnitSuffixes) {
  ProbeSpec rail{"rail_dip", ProbeTarget::rail, 3.0, {ProbeQuantity::displacement, ProbeQuantity::acceleration}};
  ProbeSpec sl{"sl", ProbeTarget::sleeper, 3.0, {ProbeQuantity::velocity}};
  EXPECT_EQ(channel_names({"w1", "w2"}, {rail, sl}),
            (std::vector<std::string>{"t_s", "x_w1_m", "F_w1_N", "zw_w1_m", "zr_w1_m", "delta_w1_m", "x_w2_m", "F_w2_N",
                                      "zw_w2_m", "zr_w2_m", "delta_w2_m", "rail_dip_u_m", "rail_dip_a_m_per_s2",
                                      "sl_v_m_per_s"}));
  EXPECT_EQ(wheel_channel(WheelChannel::force, "front"), "F_front_N");
  EXPECT_EQ(probe_suffix(ProbeQuantity::velocity), "v_m_per_s");
}

TEST(Channels, RunRecordsTheTableNamesAndOneValuePerName) {
  CaseSpec c = raildyn::testing::diff_case(100 / 3.6, 1e-3);
  c.track = raildyn::testing::diff_track_a(20, 4);
  c.vehicle.position = 5.0;
  c.output.probes = {ProbeSpec{"mid", ProbeTarget::rail, 6.5, {ProbeQuantity::displacement}},
                     ProbeSpec{"sl", ProbeTarget::sleeper, 6.5, {ProbeQuantity::acceleration}}};
  raildyn::testing::MemoryRecorder rec;
  const RunSummary s = run(c, &rec);
  EXPECT_EQ(rec.channels, channel_names({"w1"}, c.output.probes));
  ASSERT_EQ(static_cast<long>(rec.rows.size()), s.steps + 1);
  for (const auto& r : rec.rows) EXPECT_EQ(r.size(), rec.channels.size());
  EXPECT_DOUBLE_EQ(rec.column("F_w1_N").front(), s.wheels[0].static_force);
}

TEST(Postprocess, ForceHistoryKeepsTheStepsFromTheSkipAndALeadForTheLowpass) {
  PostprocessSpec pp;
  pp.enabled = true;
  pp.skip = 3e-3;
  ForceHistory plain(pp, 1e-3, 2);
  pp.lowpass_cutoffs = {100};
  ForceHistory lowpass(pp, 1e-3, 2);
  for (long n = 0; n <= 5; ++n) {
    const Eigen::Vector2d f(static_cast<double>(n), 10.0 + static_cast<double>(n));
    plain.record(n, f);
    lowpass.record(n, f);
  }
  EXPECT_EQ(plain.first(), 3);
  EXPECT_EQ(plain.kept(0), (std::vector<double>{3, 4, 5}));
  EXPECT_EQ(plain.kept(1), (std::vector<double>{13, 14, 15}));
  EXPECT_TRUE(plain.lead(0).empty());
  EXPECT_EQ(lowpass.lead(1), (std::vector<double>{10, 11, 12}));
  PostprocessSpec off;
  ForceHistory none(off, 1e-3, 2);
  none.record(0, Eigen::Vector2d(1, 2));
  EXPECT_EQ(none.wheels(), 0u);
}

TEST(Postprocess, ImpactOnsetIsTheFirstIrregularityAheadOfEachWheel) {
  CaseSpec c = raildyn::testing::diff_case(10.0, 1.0);
  c.vehicle.wheels = {raildyn::testing::diff_wheel_b("w1", 0.0), raildyn::testing::diff_wheel_b("w2", -2.0)};
  c.vehicle.position = 20.0;  // w1 at 20 m, w2 at 18 m
  EXPECT_FALSE(impact_onset(c, 0).has_value());
  c.irregularities = {CosineDipSpec{1e-4, 0.04, 25.0}, CosineDipSpec{1e-4, 0.04, 19.0}};
  EXPECT_DOUBLE_EQ(*impact_onset(c, 0), 0.5);  // the dip at 19 m is behind w1
  EXPECT_DOUBLE_EQ(*impact_onset(c, 1), 0.1);
  WheelFlatSpec flat;
  flat.length = 0.05;
  flat.depth = 1e-4;
  flat.radius = 0.46;
  flat.wheel = 1;
  flat.start = 10.0;
  c.irregularities = {flat};
  const double turn = 2 * std::numbers::pi * 0.46;
  const double first = 10.0 + std::ceil((18.0 - 10.0) / turn) * turn;  // first contact at x ≥ 18 m
  EXPECT_NEAR(*impact_onset(c, 1), (first - 18.0) / 10.0, 1e-12);
  EXPECT_FALSE(impact_onset(c, 0).has_value());  // a flat on w2 only
}

}  // namespace
