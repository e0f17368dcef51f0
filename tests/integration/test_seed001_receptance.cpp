// Seed 001 (Tao & Zhang 2022 §3.2, Fig. 5): receptance of the seed-001 track,
// run as a user would — `raildyn receptance examples/seed001_track_receptance.toml`
// — plus the 0.6 m variant, and the track modes around the paper's 336 Hz
// rail-on-pad peak. Paper: 55, 160, 336, 1070 Hz (ballast, sleeper, rail,
// pinned–pinned). raildyn's peaks are asserted as regressions (0.5 %), the
// pinned–pinned peak at 0.7 m within 2 % of 1070 Hz; docs/validation.md
// "Seed 001" explains the differences.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../support/cli.hpp"
#include "raildyn/io/case_reader.hpp"
#include "raildyn/solver/modes.hpp"
#include "raildyn/track/track.hpp"

namespace raildyn {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const std::string kReceptance = std::string(RAILDYN_SOURCE_DIR) + "/examples/seed001_track_receptance.toml";
const std::string kRun = std::string(RAILDYN_SOURCE_DIR) + "/examples/seed001_singular_defect.toml";

/// The lines of the [track] tables of a case file: from "[track]" up to the
/// first table that is not [track…].
std::string track_text(const std::string& file) {
  std::istringstream in(testing::read_text(file));
  std::string out, line;
  bool on = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '[') on = line.rfind("[track]", 0) == 0 || line.rfind("[track.", 0) == 0;
    if (on) out += line + '\n';
  }
  return out;
}

/// `raildyn receptance` on the example with `extra` arguments; the summary.
json receptance(const fs::path& dir, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args{"receptance", kReceptance, "-o", (dir / "out").string(), "-q"};
  args.insert(args.end(), extra.begin(), extra.end());
  const testing::Result r = testing::run_cli(args, dir);
  EXPECT_EQ(r.code, 0) << r.err;
  if (r.code != 0) return json();
  return json::parse(testing::read_text(dir / "out" / "summary.json"));
}

std::vector<double> peaks(const json& s, const std::string& frf) {
  std::vector<double> f;
  for (const auto& o : s["frfs"])
    if (o["name"] == frf)
      for (const auto& p : o["peaks"]["receptance"]) f.push_back(p["f_Hz"].get<double>());
  return f;
}

void expect_peaks(const json& s, const std::map<std::string, std::vector<double>>& expected) {
  for (const auto& [name, fe] : expected) {
    const auto got = peaks(s, name);
    ASSERT_EQ(got.size(), fe.size()) << name;
    for (std::size_t i = 0; i < fe.size(); ++i) EXPECT_NEAR(got[i], fe[i], 0.005 * fe[i]) << name << " peak " << i;
  }
}

TEST(Seed001Receptance, ExampleTrackIsTheTrackOfTheRunExample) {
  const std::string a = track_text(kReceptance), b = track_text(kRun);
  EXPECT_GT(a.size(), 500u);
  EXPECT_EQ(a, b);
  // … and reads to the same track (the effective input of [track]).
  const LoadedTrackCase r = load_track_case(kReceptance), c = load_track_case(kRun, {}, false);
  EXPECT_EQ(r.effective["track"], c.effective["track"]);
}

TEST(Seed001Receptance, PeaksAtSeventyCentimetreSpacing) {
  // 0.7 m (the example): ballast 51 Hz, sleeper 150 Hz at both points,
  // pinned–pinned 1059 Hz at mid-span only (prominence ≥ 1 dB); paper 55, 160,
  // 336, 1070 Hz.
  const fs::path dir = testing::scratch("seed001_");
  const json s = receptance(dir);
  ASSERT_FALSE(s.is_null());
  EXPECT_EQ(s["frequencies"]["count"], 500);
  expect_peaks(s, {{"sleeper", {51.25, 150.3}}, {"midspan", {51.13, 149.7, 1058.8}}});
  EXPECT_NEAR(peaks(s, "midspan").back(), 1070.0, 0.02 * 1070);
}

TEST(Seed001Receptance, PeaksAtSixtyCentimetreSpacing) {
  // Zhai's usual 0.6 m: the pinned–pinned peak moves to 1442 Hz, 35 % above
  // the paper's 1070 Hz, so the example uses 0.7 m (SPEC §2).
  const fs::path dir = testing::scratch("seed001_");
  const json s =
      receptance(dir, {"--set", "track.bays=120", "--set", "track.spacing=\"0.6 m\"", "--set",
                       "receptance.point.0.at=\"sleeper 60\"", "--set", "receptance.point.1.at=\"midspan 60\""});
  ASSERT_FALSE(s.is_null());
  expect_peaks(s, {{"sleeper", {50.88, 154.1}}, {"midspan", {50.80, 153.7, 1441.1}}});
  EXPECT_GT(std::abs(peaks(s, "midspan").back() - 1070.0), 0.3 * 1070);
}

TEST(Seed001Receptance, RailOnPadModeExistsButIsNoReceptancePeak) {
  // The paper's r3 = 336 Hz (rail on pads). raildyn's undamped modes of the
  // 0.7 m track: no mode in 300–328 Hz, then the rail-on-pads band starts at
  // 328.8 Hz (rail energy share 0.56, rail in anti-phase with the sleepers:
  // correlation −1), 2.1 % below the paper's peak. So the mode exists; the
  // 7.5e4 N s/m pads damp it so much that the receptance has no local maximum
  // between the sleeper and the pinned–pinned peaks (three peaks only, above).
  // The pinned–pinned mode: 1056 Hz (mid-span share > 0.9).
  const LoadedTrackCase c = load_track_case(kReceptance);
  const Track track(c.track);
  ModeOptions o;
  o.f_min = 300;
  o.count = 3;
  const Modes m = sparse_modes(track.mass(), track.stiffness(), o);
  ASSERT_EQ(m.omega.size(), 3);
  const double f_rp = m.frequencies()[0];
  EXPECT_NEAR(f_rp, 328.8, 0.005 * 328.8);
  EXPECT_EQ(modes_below(track.mass(), track.stiffness(), 300.0),
            modes_below(track.mass(), track.stiffness(), f_rp - 0.5));
  const ModeParticipation p = mode_participation(track, m.shapes.col(0));
  EXPECT_LT(p.rail_sleeper_correlation, -0.5);
  EXPECT_GT(p.rail_energy, 0.5);
  EXPECT_NEAR(f_rp, 336.0, 0.03 * 336);

  ModeOptions pp;
  pp.f_min = 1000;
  pp.count = 80;  // 1000 … ≈ 1150 Hz
  const Modes q = sparse_modes(track.mass(), track.stiffness(), pp);
  double best = 0, f_pp = 0;
  for (Eigen::Index k = 0; k < q.omega.size(); ++k) {
    const ModeParticipation r = mode_participation(track, q.shapes.col(k));
    if (r.rail_energy >= 0.9 && r.midspan_share > best) {
      best = r.midspan_share;
      f_pp = q.frequencies()[k];
    }
  }
  EXPECT_GT(best, 0.9);
  EXPECT_NEAR(f_pp, 1056.0, 0.005 * 1056);
}

}  // namespace
}  // namespace raildyn
