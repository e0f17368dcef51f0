// `raildyn receptance` on examples/welded_and_insulated_joint.toml (rail
// joints, docs/theory.md §1.8): the written FRFs are the library's for the
// track the reader builds ([[track.joint]]: a welded hinge and a fishplated
// insulated joint with a 5 mm gap), the rail end at the insulated joint is
// the most flexible point at low frequency, and the welded joint is the same
// as the track without it.

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "../support/cli.hpp"
#include "raildyn/io/case_reader.hpp"
#include "raildyn/solver/frequency_response.hpp"
#include "raildyn/track/track.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kJoints = std::string(RAILDYN_SOURCE_DIR) + "/examples/welded_and_insulated_joint.toml";

std::map<std::string, std::vector<double>> read_columns(const fs::path& file) {
  std::map<std::string, std::vector<double>> col;
  std::istringstream in(raildyn::testing::read_text(file));
  std::string line;
  std::vector<std::string> header;
  if (!std::getline(in, line)) return col;
  std::stringstream h(line);
  for (std::string name; std::getline(h, name, ',');) header.push_back(name);
  while (std::getline(in, line)) {
    std::stringstream r(line);
    std::size_t k = 0;
    for (std::string v; std::getline(r, v, ',') && k < header.size(); ++k) col[header[k]].push_back(std::stod(v));
  }
  return col;
}

TEST(JointReceptance, ExampleWritesTheLibrarysFrfsOfTheJointedTrack) {
  const fs::path dir = raildyn::testing::scratch("joint_receptance_");
  const raildyn::testing::Result r =
      raildyn::testing::run_cli({"receptance", kJoints, "-o", (dir / "out").string(), "-q"}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto c = read_columns(dir / "out" / "receptance.csv");
  ASSERT_TRUE(c.count("f_Hz"));
  const std::vector<double>& f = c.at("f_Hz");
  ASSERT_EQ(f.size(), 400u);

  const raildyn::LoadedTrackCase lc = raildyn::load_track_case(kJoints);
  ASSERT_EQ(lc.track.joints.size(), 2u);
  EXPECT_EQ(lc.track.joints[1].type, raildyn::JointType::fishplate);
  EXPECT_EQ(lc.track.joints[1].rotational_stiffness, 0.0);  // the fishplate's default: the bar alone
  const raildyn::Track track(lc.track);
  const std::vector<std::string> names = {"rail_end", "midspan", "sleeper", "welded"};
  const std::vector<double> x = {25.9975, 19.5, 19.175, 13.0};
  std::vector<double> some = {f[0], f[100], f[250], f[399]};
  const auto lib = raildyn::track_receptances(track, x, x, some);
  for (std::size_t k = 0; k < some.size(); ++k) {
    const std::size_t row = k == 0 ? 0 : k == 1 ? 100 : k == 2 ? 250 : 399;
    for (std::size_t p = 0; p < names.size(); ++p) {
      const std::complex<double> written(c.at(names[p] + "_re_m_per_N")[row], c.at(names[p] + "_im_m_per_N")[row]);
      EXPECT_LT(std::abs(written - lib[k](p, p)), 1e-6 * std::abs(lib[k](p, p))) << names[p] << " " << some[k];
    }
  }
  // 10 Hz: the insulated joint's rail end, held by the bar alone, is the most
  // flexible point (library: 2.0 times a mid-span), a sleeper the stiffest.
  EXPECT_GT(c.at("rail_end_abs_m_per_N")[0], 1.5 * c.at("midspan_abs_m_per_N")[0]);
  EXPECT_GT(c.at("midspan_abs_m_per_N")[0], c.at("sleeper_abs_m_per_N")[0]);
  // The welded joint is invisible: the same as the track without it.
  raildyn::TrackSpec without = lc.track;
  without.joints.erase(without.joints.begin());
  const auto plain = raildyn::track_receptances(raildyn::Track(without), {13.0}, {13.0}, some);
  for (std::size_t k = 0; k < some.size(); ++k)
    EXPECT_LT(std::abs(lib[k](3, 3) - plain[k](0, 0)), 1e-9 * std::abs(plain[k](0, 0))) << some[k];
}

}  // namespace
