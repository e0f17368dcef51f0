// Reading absorbing rail ends (docs/input.md §4.2.9): ends = "absorbing" and
// [track.absorbing] give the designed layer; bad input names file:line:key;
// wheels, receptance points and decay positions are kept out of the layers.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "raildyn/core/error.hpp"
#include "raildyn/io/case_reader.hpp"
#include "raildyn/track/absorbing_layer.hpp"

namespace raildyn {
namespace {

std::string flagship() {
  std::ifstream in(std::string(RAILDYN_SOURCE_DIR) + "/examples/flagship_diff_dip.toml", std::ios::binary);
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

/// The flagship (100 bays of track A, wheel 27 → 32 m) with `ends` = `ends` and `tail` appended.
std::string with_ends(const std::string& ends, const std::string& tail = "") {
  std::string t = flagship();
  const std::string old = "ends = \"clamped\"";
  const auto p = t.find(old);
  EXPECT_NE(p, std::string::npos);
  t.replace(p, old.size(), "ends = \"" + ends + "\"");
  return t + "\n" + tail;
}

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    load_case_text(text, "case.toml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(AbsorbingInput, EndsAbsorbingGivesTheDesignedLayerBehindClampedEnds) {
  const LoadedCase c = load_case_text(with_ends("absorbing"), "case.toml");
  const TrackSpec& t = c.spec.track;
  EXPECT_EQ(t.left_end, RailEnd::clamped);
  EXPECT_EQ(t.right_end, RailEnd::clamped);
  AbsorbingTarget target;
  target.spacing = 0.65;
  EXPECT_EQ(t.absorbing, absorbing_layer_design(t.section, target));
  EXPECT_NEAR(t.absorbing.length, 0.5 * free_rail_wavelength(t.section, 100), 1e-12);
  bool noted = false;
  for (const std::string& n : c.spec.notes) noted = noted || n.find("absorbing rail ends") != std::string::npos;
  EXPECT_TRUE(noted);

  const LoadedCase d = load_case_text(with_ends("absorbing",
                                                "[track.absorbing]\nlength = \"5 m\"\nattenuation = 40\n"
                                                "frequency_range = [\"50 Hz\", \"2 kHz\"]\npower = 3\n"),
                                      "case.toml");
  target = {40, 50, 2000, 5.0, 0.5, 0.65, 3};
  EXPECT_EQ(d.spec.track.absorbing, absorbing_layer_design(d.spec.track.section, target));
  EXPECT_EQ(d.spec.track.absorbing.length, 5.0);
  // Without absorbing ends nothing is added.
  EXPECT_EQ(load_case_text(flagship(), "case.toml").spec.track.absorbing, AbsorbingLayer{});
}

TEST(AbsorbingInput, BadInputNamesTheKey) {
  EXPECT_NE(error_of(with_ends("clamped", "[track.absorbing]\nlength = \"3 m\"\n"))
                .find("track.absorbing: describes the absorbing rail ends: give track.ends = \"absorbing\""),
            std::string::npos);
  const std::string too_long = error_of(with_ends("absorbing", "[track.absorbing]\nlength = \"40 m\"\n"));
  EXPECT_NE(too_long.find("track.absorbing.length = \"40 m\": the absorbing layers (40 m at each rail end) need a "
                          "rail of at least 80 m"),
            std::string::npos)
      << too_long;
  const std::string band =
      error_of(with_ends("absorbing", "[track.absorbing]\nfrequency_range = [\"3 kHz\", \"100 Hz\"]\n"));
  EXPECT_NE(band.find("track.absorbing.frequency_range"), std::string::npos) << band;
  const std::string zero = error_of(with_ends("absorbing", "[track.absorbing]\nattenuation = 0\n"));
  EXPECT_NE(zero.find("track.absorbing.attenuation"), std::string::npos) << zero;
  const std::string power = error_of(with_ends("absorbing", "[track.absorbing]\npower = 0.5\n"));
  EXPECT_NE(power.find("power"), std::string::npos) << power;
  EXPECT_NE(error_of(with_ends("absorbing", "[track.absorbing]\nlenght = \"3 m\"\n")).find("did you mean 'length'"),
            std::string::npos);
  const std::string unknown = error_of(with_ends("sponge"));
  EXPECT_NE(unknown.find("clamped, pinned, free, absorbing"), std::string::npos) << unknown;
  for (const std::string& e : {too_long, band, zero, power}) EXPECT_EQ(e.rfind("case.toml:", 0), 0u) << e;
}

TEST(AbsorbingInput, WheelsStayOutOfTheLayers) {
  // The flagship's wheel runs 27 → 32 m on a 65 m rail: fine with 3 m layers,
  // refused with 35 m … 30 m layers that reach it.
  EXPECT_EQ(error_of(with_ends("absorbing", "[track.absorbing]\nlength = \"3 m\"\n")), "");
  const std::string e = error_of(with_ends("absorbing", "[track.absorbing]\nlength = \"30 m\"\n"));
  EXPECT_NE(e.find("vehicle.position: wheel 'w1' would run from x = 27 m to x = 32 m, into an absorbing layer"),
            std::string::npos)
      << e;
}

TEST(AbsorbingInput, ReceptancePointsAndDecayPositionsStayOutOfTheLayers) {
  std::ifstream in(std::string(RAILDYN_SOURCE_DIR) + "/examples/seed002_track_receptance.toml", std::ios::binary);
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  const std::vector<std::string> absorbing = {"track.ends=\"absorbing\""};
  EXPECT_NO_THROW(load_track_case_text(text, "case.toml", absorbing));
  auto error = [&](std::vector<std::string> o) {
    o.insert(o.begin(), absorbing.begin(), absorbing.end());
    try {
      load_track_case_text(text, "case.toml", o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string point = error({"receptance.point.0.at=\"sleeper 2\""});
  EXPECT_NE(point.find("receptance.point.0.at = \"sleeper 2\": x = 0.975 m lies in an absorbing layer"),
            std::string::npos)
      << point;
  // The default decay_at centres the positions on the rail, between the layers; mid-span 2 is in one.
  EXPECT_EQ(error({"receptance.decay_rate=true", "receptance.decay_f_max=\"2 kHz\""}), "");
  const std::string decay =
      error({"receptance.decay_rate=true", "receptance.decay_f_max=\"2 kHz\"", "receptance.decay_at=\"midspan 2\""});
  EXPECT_NE(decay.find("receptance.decay_at = \"midspan 2\": the decay positions run from x = 1.3 m to"),
            std::string::npos)
      << decay;
}

}  // namespace
}  // namespace raildyn
