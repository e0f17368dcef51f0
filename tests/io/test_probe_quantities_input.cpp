// [[output.probe]] quantities of the forces in the track (issue 16): which
// targets they take and what they need, refused with file:line:key.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

#include "raildyn/core/error.hpp"
#include "raildyn/io/case_reader.hpp"

namespace raildyn {
namespace {

const char* const kName = "case.toml";

std::string flagship() {
  std::ifstream in(std::string(RAILDYN_SOURCE_DIR) + "/examples/flagship_diff_dip.toml", std::ios::binary);
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto p = text.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  EXPECT_EQ(text.find(from, p + 1), std::string::npos) << from << " occurs twice";
  if (p != std::string::npos) text.replace(p, from.size(), to);
  return text;
}

int line_of(const std::string& text, const std::string& needle) {
  const auto p = text.find(needle);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(p), '\n'));
}

std::string error_of(const std::string& text) {
  try {
    load_case_text(text, kName, {});
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected InputError";
  return {};
}

const std::string kRailProbe = "quantities = [\"displacement\", \"acceleration\"]";
const std::string kSleeperProbe =
    "x = \"30.225 m\"             # the sleeper just after the dip\nquantities = [\"displacement\"]";

TEST(ProbeQuantityInput, ReadsTheForceQuantities) {
  std::string text = replaced(flagship(), kRailProbe,
                              "quantities = [\"bending_moment\", \"shear_force\", \"pad_force\", \"ballast_force\"]");
  text = replaced(text, kSleeperProbe, "x = \"30.225 m\"\nquantities = [\"pad_force\", \"displacement\"]");
  const LoadedCase c = load_case_text(text, kName, {});
  ASSERT_EQ(c.spec.output.probes.size(), 2u);
  EXPECT_EQ(c.spec.output.probes[0].quantities, (std::vector{ProbeQuantity::bending_moment, ProbeQuantity::shear_force,
                                                             ProbeQuantity::pad_force, ProbeQuantity::ballast_force}));
  EXPECT_EQ(c.spec.output.probes[1].quantities, (std::vector{ProbeQuantity::pad_force, ProbeQuantity::displacement}));
}

TEST(ProbeQuantityInput, RefusesARailForceOnASleeperProbe) {
  const std::string text = replaced(flagship(), kSleeperProbe, "x = \"30.225 m\"\nquantities = [\"bending_moment\"]");
  const std::string msg = error_of(text);
  EXPECT_TRUE(msg.starts_with(std::string(kName) + ":" + std::to_string(line_of(text, "[\"bending_moment\"]")) +
                              ": output.probe.1.quantities"))
      << msg;
  EXPECT_NE(msg.find("bending_moment is a quantity of the rail: use on = \"rail\""), std::string::npos) << msg;
}

TEST(ProbeQuantityInput, RefusesBallastPressureWithoutBearingArea) {
  const std::string text = replaced(flagship(), kRailProbe, "quantities = [\"ballast_pressure\"]");
  const std::string msg = error_of(text);
  EXPECT_TRUE(msg.starts_with(std::string(kName) + ":" + std::to_string(line_of(text, "[\"ballast_pressure\"]")) +
                              ": output.probe.0.quantities"))
      << msg;
  EXPECT_NE(msg.find("bearing_area"), std::string::npos) << msg;
}

TEST(ProbeQuantityInput, RefusesBendingStressWithoutSectionModulus) {
  const std::string text = replaced(flagship(), kRailProbe, "quantities = [\"bending_stress\"]");
  const std::string msg = error_of(text);
  EXPECT_TRUE(msg.starts_with(std::string(kName) + ":" + std::to_string(line_of(text, "[\"bending_stress\"]")) +
                              ": output.probe.0.quantities"))
      << msg;
  EXPECT_NE(msg.find("section_modulus"), std::string::npos) << msg;
}

}  // namespace
}  // namespace raildyn
