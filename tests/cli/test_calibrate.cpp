// Tests of `raildyn calibrate` through the binary (docs/input.md §13): the
// shipped example (examples/calibrate_synthetic.toml, its synthetic data made
// from stated true values) recovers them within 2 σ and writes its files;
// fitted.toml is accepted by `raildyn receptance` and, for a full case, by
// the reader of `raildyn run`; bad input exits 2 with file:line:key and
// writes nothing.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "raildyn/io/case_reader.hpp"

#include "../support/cli.hpp"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using raildyn::testing::read_text;
using raildyn::testing::replaced;
using raildyn::testing::run_cli;
using raildyn::testing::write_text;

const fs::path kExample = fs::path(RAILDYN_SOURCE_DIR) / "examples" / "calibrate_synthetic.toml";
const fs::path kData = fs::path(RAILDYN_SOURCE_DIR) / "examples" / "data" / "measured_receptance.csv";

// The example, shortened to 2 starts: the true values stated in the example
// (180 MN/m, 30 kN s/m, 80 MN/m, 60 kN s/m) lie within the 2-σ intervals.
TEST(CalibrateCli, ExampleRecoversTheStatedTrueValues) {
  const fs::path dir = raildyn::testing::scratch("calibrate_example_");
  const auto r = run_cli(
      {"calibrate", kExample.string(), "-o", (dir / "out").string(), "--set", "calibrate.starts=2", "--threads", "2"},
      dir);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"calibration.json", "fit.csv", "fitted.toml"}) EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  const json j = json::parse(read_text(dir / "out" / "calibration.json"));
  const std::vector<std::pair<std::string, double>> truth = {{"track.pad.stiffness", 180e6},
                                                             {"track.pad.damping", 30e3},
                                                             {"track.ballast.stiffness", 80e6},
                                                             {"track.ballast.damping", 60e3}};
  ASSERT_EQ(j["parameters"].size(), truth.size());
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const json& p = j["parameters"][i];
    EXPECT_EQ(p["key"], truth[i].first);
    const double z = std::log(p["value"].get<double>() / truth[i].second) / p["sigma_log"].get<double>();
    EXPECT_LE(std::abs(z), 2.0) << truth[i].first << " = " << p["value"];
    EXPECT_LT(p["interval_1sigma"][0].get<double>(), p["value"].get<double>());
    EXPECT_GT(p["interval_1sigma"][1].get<double>(), p["value"].get<double>());
  }
  EXPECT_EQ(j["parameters"][0]["unit"], "N/m");
  EXPECT_EQ(j["parameters"][1]["unit"], "N s/m");
  // The noise of the synthetic data is 0.5 dB: so is the residual.
  for (const json& d : j["data"]) {
    EXPECT_NEAR(d["rms_dB"].get<double>(), 0.5, 0.1) << d["name"];
    EXPECT_FALSE(d["systematic_residuals"].get<bool>()) << d["name"];
  }
  EXPECT_EQ(j["starts"].size(), 2u);
  EXPECT_GE(j["fit"]["starts_at_best"].get<int>(), 1);
  EXPECT_EQ(j["correlation"].size(), 4u);
  EXPECT_EQ(j["set"].size(), 4u);
  // fit.csv: a row per data set and frequency (2 × 200).
  const std::string csv = read_text(dir / "out" / "fit.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 401);
  EXPECT_EQ(csv.rfind("dataset,f_Hz,measured_level,fitted_level,level_unit,residual_dB", 0), 0u);

  // raildyn plot: measured vs fitted with residuals, and the correlation matrix.
  const auto pl = run_cli({"plot", (dir / "out").string(), "-q"}, dir);
  ASSERT_EQ(pl.code, 0) << pl.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "figures" / "calibration_fit.png"));
  EXPECT_TRUE(fs::exists(dir / "out" / "figures" / "calibration_correlation.png"));

  // fitted.toml is a case `raildyn receptance` runs as it stands, and its
  // receptance at the fitted values is the fitted curve of fit.csv.
  const auto rr =
      run_cli({"receptance", (dir / "out" / "fitted.toml").string(), "-o", (dir / "rec").string(), "-q"}, dir);
  ASSERT_EQ(rr.code, 0) << rr.err;
  const std::string rec = read_text(dir / "rec" / "receptance.csv");
  std::istringstream in(rec);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);  // 50 Hz
  const double abs0 = std::stod(row.substr(row.find(',') + 1));
  std::istringstream fit(csv);
  std::getline(fit, header);
  std::getline(fit, row);  // direct_sleeper, 50 Hz
  std::stringstream rs(row);
  std::vector<std::string> cols;
  for (std::string c; std::getline(rs, c, ',');) cols.push_back(c);
  ASSERT_GE(cols.size(), 4u);
  EXPECT_NEAR(20 * std::log10(abs0), std::stod(cols[3]), 1e-9);
}

// A full `raildyn run` case with [receptance] and [calibrate]: fitted.toml is
// read by the reader of `raildyn run` (load_case) with the fitted value.
TEST(CalibrateCli, FittedCaseIsAcceptedByRun) {
  const fs::path dir = raildyn::testing::scratch("calibrate_run_");
  std::string text = read_text(fs::path(RAILDYN_SOURCE_DIR) / "examples" / "seed001_singular_defect.toml");
  text += R"(
[receptance]
rail = "infinite"
f_min = "50 Hz"
f_max = "2 kHz"
count = 40
excitation = ["sleeper"]
[[receptance.point]]
name = "sleeper"
at = "sleeper 52"
[calibrate]
rail = "infinite"
starts = 1
[[calibrate.parameter]]
key = "track.pad.stiffness"
start = "100 MN/m"
bounds = ["10 MN/m", "1 GN/m"]
[[calibrate.data]]
name = "direct"
file = "measured.csv"
column = "sleeper"
excitation = "sleeper"
)";
  write_text(dir / "case.toml", text);
  // The "measurement": raildyn's own receptance of the case (pad 1.2e8 N/m).
  auto r = run_cli({"receptance", (dir / "case.toml").string(), "-o", (dir / "m").string(), "-q"}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  fs::copy_file(dir / "m" / "receptance.csv", dir / "measured.csv");
  r = run_cli({"calibrate", (dir / "case.toml").string(), "-o", (dir / "out").string(), "-q"}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const raildyn::LoadedCase fitted = raildyn::load_case((dir / "out" / "fitted.toml").string());
  EXPECT_NEAR(fitted.spec.track.supports.front().pad.stiffness, 1.2e8, 1e-5 * 1.2e8);
}

/// `text` with every occurrence of `from` replaced by `to`.
std::string replaced_all(std::string text, const std::string& from, const std::string& to) {
  for (auto p = text.find(from); p != std::string::npos; p = text.find(from, p + to.size()))
    text.replace(p, from.size(), to);
  return text;
}

/// The case `text` and its data file in `dir`.
fs::path bad_case(const fs::path& dir, const std::string& text, const std::string& data) {
  write_text(dir / "data.csv", data);
  write_text(dir / "case.toml", text);
  return dir / "case.toml";
}

struct Bad {
  const char* name;
  std::string from, to;  // replacement in the example's text ("" = none)
  std::string data;      // the data file ("" = the example's)
  std::string expected;  // in the message
};

TEST(CalibrateCli, BadInputExitsTwoWithFileLineKeyAndWritesNothing) {
  const std::string good = read_text(kData);
  const std::string header =
      "f_Hz,sleeper_abs_m_per_N,sleeper_phase_rad,sleeper_to_midspan_abs_m_per_N,"
      "sleeper_to_midspan_phase_rad\n";
  const std::vector<Bad> cases = {
      {"nan", "", "", header + "50,1e-9,0,1e-9,0\n60,nan,0,1e-9,0\n70,1e-9,0,1e-9,0\n", "data.csv:3: "},
      {"unsorted", "", "", header + "50,1e-9,0,1e-9,0\n70,1e-9,0,1e-9,0\n60,1e-9,0,1e-9,0\n", "not sorted"},
      {"duplicated", "", "", header + "50,1e-9,0,1e-9,0\n60,1e-9,0,1e-9,0\n60,1e-9,0,1e-9,0\n", "duplicated"},
      {"band outside", "band = [\"50 Hz\", \"2 kHz\"]\n\n[[calibrate.data]]",
       "band = [\"20 Hz\", \"2 kHz\"]\n\n[[calibrate.data]]", "", "calibrate.data.0.band"},
      {"unknown key", "key = \"track.pad.damping\"", "key = \"track.pad.dampign\"", "", "calibrate.parameter"},
      {"not numeric", "key = \"track.pad.damping\"", "key = \"track.rail.model\"", "", "not a number"},
      {"inverted bounds", "bounds = [\"2 kN s/m\", \"500 kN s/m\"]", "bounds = [\"500 kN s/m\", \"2 kN s/m\"]", "",
       "calibrate.parameter.1.bounds"},
      {"start outside", "start = \"25 kN s/m\"", "start = \"1 kN s/m\"", "", "calibrate.parameter.1.start"},
      {"wrong dimension", "start = \"25 kN s/m\"", "start = \"25 kg\"", "", "calibrate.parameter.1.start"},
  };
  for (const Bad& b : cases) {
    const fs::path dir = raildyn::testing::scratch(std::string("calibrate_bad_"));
    std::string text = replaced_all(read_text(kExample), "data/measured_receptance.csv", "data.csv");
    if (!b.from.empty()) {
      ASSERT_NE(text.find(b.from), std::string::npos) << b.name;
      text = replaced(text, b.from, b.to);
    }
    const fs::path c = bad_case(dir, text, b.data.empty() ? good : b.data);
    const auto r = run_cli({"calibrate", c.string(), "-o", (dir / "out").string()}, dir);
    EXPECT_EQ(r.code, 2) << b.name << ": " << r.err;
    EXPECT_NE(r.err.find(b.expected), std::string::npos) << b.name << ": " << r.err;
    EXPECT_NE(r.err.find(".toml:"), std::string::npos) << b.name << ": " << r.err;  // file:line
    EXPECT_FALSE(fs::exists(dir / "out")) << b.name;
    EXPECT_TRUE(raildyn::testing::partial_folders(dir).empty()) << b.name;
  }
}

}  // namespace
