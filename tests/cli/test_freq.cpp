// Tests of `raildyn freq` run through the binary (docs/input.md §11): the
// seed-004 example (files, columns, the wheels and their Hertz springs, the
// coupling peaks every V/a, the force columns for 1 µm), thread-count
// independence bit for bit, the finite 100-bay rail against the infinite one,
// the same file as a `raildyn run` / `raildyn receptance` case, and bad input
// (exit 2, file:line, nothing written).
//
// Each test works in its own folder under $RAILDYN_TEST_TMP.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../support/cli.hpp"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const std::string kExample = std::string(RAILDYN_SOURCE_DIR) + "/examples/seed004_two_wheels.toml";

using raildyn::testing::read_text;
using raildyn::testing::replaced;
using raildyn::testing::Result;
using raildyn::testing::write_text;

fs::path scratch() { return raildyn::testing::scratch("freq_"); }

Result raildyn(const std::vector<std::string>& args, const fs::path& dir) {
  return raildyn::testing::run_cli(args, dir);
}

struct Csv {
  std::vector<std::string> header;
  std::map<std::string, std::vector<double>> col;
  std::size_t rows = 0;
};

Csv read_csv(const fs::path& file) {
  Csv c;
  std::istringstream in(read_text(file));
  std::string line;
  std::getline(in, line);
  std::stringstream h(line);
  for (std::string name; std::getline(h, name, ',');) c.header.push_back(name);
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::size_t i = 0;
    for (std::string v; std::getline(row, v, ','); ++i) c.col[c.header.at(i)].push_back(std::stod(v));
    ++c.rows;
  }
  return c;
}

TEST(FreqCli, Seed004ExampleWritesContactForcesAndRailReceptances) {
  const fs::path dir = scratch();
  const Result r = raildyn({"freq", kExample, "-o", (dir / "out").string(), "--threads", "2"}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("w1 at x = 30 m"), std::string::npos) << r.out;
  const json s = json::parse(read_text(dir / "out" / "summary.json"));
  EXPECT_EQ(s["command"], "freq");
  ASSERT_EQ(s["wheels"].size(), 2u);
  EXPECT_DOUBLE_EQ(s["wheels"][0]["x_m"].get<double>(), 30.0);
  EXPECT_NEAR(s["wheels"][1]["x_m"].get<double>(), 28.2, 1e-12);
  EXPECT_NEAR(std::abs(s["wheels"][1]["from_nearest_sleeper_m"].get<double>()), 0.3, 1e-9);  // mid-span, 3 bays back
  // k_H = 1.5 C_H^(2/3) P0^(1/3): C_H = 9.3015e10 N/m^1.5 (seed 002 curvatures), P0 = 98.1 kN.
  const double ch = s["hertz_coefficient_N_per_m1.5"].get<double>();
  EXPECT_NEAR(ch, 9.30e10, 0.01e10);
  EXPECT_NEAR(s["wheels"][0]["hertz_stiffness_N_per_m"].get<double>(), 1.5 * std::cbrt(ch * ch * 98.1e3), 1.0);
  EXPECT_NEAR(s["wheels"][1]["delay_s"].get<double>(), 1.8 / (120 / 3.6), 1e-12);
  // Coupling peaks every V/a (18.5 Hz) in the ratio to the single-wheel force.
  for (const auto& w : s["wheels"]) {
    const auto& cp = w["coupling_peaks"];
    EXPECT_NEAR(cp["V_over_a_Hz"].get<double>(), 18.5185, 1e-3);
    EXPECT_NEAR(cp["median_spacing_Hz"].get<double>(), 18.52, 0.05 * 18.52);
  }

  const Csv c = read_csv(dir / "out" / "contact_force.csv");
  ASSERT_EQ(c.rows, 3997u);
  EXPECT_EQ(c.header.at(0), "f_Hz");
  EXPECT_EQ(c.header.at(1), "w1_abs_N_per_m");
  EXPECT_EQ(c.header.size(), 1u + 2 * 9);
  for (std::size_t k = 0; k < c.rows; k += 97) {
    // 1 µm of roughness: the force columns are |dP/r| × 1e-6 m; re/im agree with abs/phase.
    EXPECT_NEAR(c.col.at("w1_N")[k], 1e-6 * c.col.at("w1_abs_N_per_m")[k], 1e-12 * c.col.at("w1_N")[k]);
    EXPECT_NEAR(std::hypot(c.col.at("w2_re_N_per_m")[k], c.col.at("w2_im_N_per_m")[k]), c.col.at("w2_abs_N_per_m")[k],
                1e-9 * c.col.at("w2_abs_N_per_m")[k]);
    EXPECT_NEAR(c.col.at("w1_ratio_dB")[k],
                20 * std::log10(c.col.at("w1_abs_N_per_m")[k] / c.col.at("w1_single_abs_N_per_m")[k]), 1e-9);
  }
  // Both wheels stand at mid-span 3 bays apart on the infinite rail: alone, they are the same wheel.
  for (std::size_t k = 0; k < c.rows; k += 41)
    EXPECT_NEAR(c.col.at("w1_single_abs_N_per_m")[k], c.col.at("w2_single_abs_N_per_m")[k],
                1e-9 * c.col.at("w1_single_abs_N_per_m")[k]);

  const Csv g = read_csv(dir / "out" / "rail_receptance.csv");
  ASSERT_EQ(g.rows, 3997u);
  for (std::size_t k = 0; k < g.rows; k += 53) {  // reciprocity
    EXPECT_NEAR(g.col.at("G_w1_w2_re_m_per_N")[k], g.col.at("G_w2_w1_re_m_per_N")[k],
                1e-10 * g.col.at("G_w1_w2_abs_m_per_N")[k]);
    EXPECT_NEAR(g.col.at("G_w1_w2_im_m_per_N")[k], g.col.at("G_w2_w1_im_m_per_N")[k],
                1e-10 * g.col.at("G_w1_w2_abs_m_per_N")[k]);
  }
}

TEST(FreqCli, ResultsDoNotDependOnThreadsAndFiniteRailConvergesToInfinite) {
  const fs::path dir = scratch();
  const std::vector<std::string> common = {"--set", "freq.count=300", "-q"};
  auto run = [&](const std::string& name, std::vector<std::string> extra) {
    std::vector<std::string> args = {"freq", kExample, "-o", (dir / name).string()};
    args.insert(args.end(), common.begin(), common.end());
    args.insert(args.end(), extra.begin(), extra.end());
    const Result r = raildyn(args, dir);
    EXPECT_EQ(r.code, 0) << r.err;
  };
  run("inf1", {"--threads", "1"});
  run("inf3", {"--threads", "3"});
  run("fin1", {"--threads", "1", "--set", "freq.rail=finite"});
  run("fin2", {"--threads", "2", "--set", "freq.rail=finite"});
  for (const char* file : {"contact_force.csv", "rail_receptance.csv"}) {
    EXPECT_EQ(read_text(dir / "inf1" / file), read_text(dir / "inf3" / file)) << file;
    EXPECT_EQ(read_text(dir / "fin1" / file), read_text(dir / "fin2" / file)) << file;
  }
  // The 100-bay finite track (clamped ends 30 m away) against the infinite one:
  // measured 6.6e-14 below 300 Hz, 5.8e-7 below 600 Hz, 1.8e-4 below 900 Hz, 7 % at most (1064 Hz,
  // at the pinned–pinned band edge, where the waves decay least).
  const Csv a = read_csv(dir / "fin1" / "contact_force.csv"), b = read_csv(dir / "inf1" / "contact_force.csv");
  ASSERT_EQ(a.rows, b.rows);
  for (std::size_t k = 0; k < a.rows; ++k)
    for (const char* col : {"w1_abs_N_per_m", "w2_abs_N_per_m", "w1_single_abs_N_per_m"}) {
      const double rel = std::abs(a.col.at(col)[k] / b.col.at(col)[k] - 1);
      EXPECT_LT(rel, a.col.at("f_Hz")[k] < 900 ? 1e-3 : 0.1) << col << " at " << a.col.at("f_Hz")[k] << " Hz";
    }
  const json s = json::parse(read_text(dir / "fin1" / "summary.json"));
  EXPECT_NE(s["rail"]["model"].get<std::string>().find("finite"), std::string::npos);
}

TEST(FreqCli, SameFileServesRunAndReceptance) {
  const fs::path dir = scratch();
  // raildyn run reads [track], [vehicle], [contact], [solver]; it checks [freq] and ignores it.
  const Result run = raildyn({"run", kExample, "-o", (dir / "run").string(), "-q"}, dir);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.err.find("[freq] is used by `raildyn freq` only"), std::string::npos) << run.err;
  const std::string bad = replaced(read_text(kExample), "roughness = \"1 um\"", "roughnes = \"1 um\"");
  write_text(dir / "typo.toml", bad);
  const Result typo = raildyn({"run", (dir / "typo.toml").string(), "-o", (dir / "run2").string(), "-q"}, dir);
  EXPECT_EQ(typo.code, 2);
  EXPECT_NE(typo.err.find("freq.roughnes: unknown key (did you mean 'roughness'?"), std::string::npos) << typo.err;
  EXPECT_FALSE(fs::exists(dir / "run2"));
  // raildyn modes (track-only reader) ignores [freq] with the other tables.
  const Result modes = raildyn({"modes", kExample, "-o", (dir / "modes").string(), "-q", "--count", "3"}, dir);
  EXPECT_EQ(modes.code, 0) << modes.err;
  EXPECT_NE(modes.err.find("[freq]"), std::string::npos) << modes.err;
}

TEST(FreqCli, BadInputIsRejectedWithFileLineAndNothingWritten) {
  const fs::path dir = scratch();
  const std::string text = read_text(kExample);
  struct Case {
    std::string from, to, message;
  };
  const std::vector<Case> cases = {
      {"at = \"midspan 50\"", "at = \"midspan 500\"",
       "freq.at = \"midspan 500\": midspan 500 does not exist: expected \"sleeper K\" (K = 1 … 100) or \"midspan K\""},
      {"at = \"midspan 50\"", "at = \"middle 50\"", "freq.at = \"middle 50\": expected \"sleeper K\""},
      {"f_min = \"2 Hz\"", "f_min = 0", "freq.f_min = 0: must be > 0 [Hz]"},
      {"f_min = \"2 Hz\"", "f_min = \"3 kHz\"", "freq.f_min = \"3 kHz\": must be below f_max = 2000 Hz"},
      {"rail = \"infinite\"", "rail = \"periodic\"",
       "freq.rail = \"periodic\": unknown value (valid: infinite, finite)"},
      {"at = \"midspan 50\"", "x = \"60.5 m\"\nrail2 = 1", "freq.rail2: unknown key"},
      {"f_max = \"2 kHz\"", "f_max = \"9 kHz\"", "freq.f_max = \"9 kHz\": the rail mesh cannot resolve this frequency"},
  };
  for (const Case& c : cases) {
    write_text(dir / "bad.toml", replaced(text, c.from, c.to));
    const Result r = raildyn({"freq", (dir / "bad.toml").string(), "-o", (dir / "out").string()}, dir);
    EXPECT_EQ(r.code, 2) << c.to << ": " << r.err;
    EXPECT_NE(r.err.find((dir / "bad.toml").string() + ":"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out"));
    EXPECT_TRUE(raildyn::testing::partial_folders(dir).empty());
  }
  // A finite rail needs the wheels on it.
  write_text(dir / "off.toml", replaced(replaced(text, "at = \"midspan 50\"", "x = \"60.5 m\""), "rail = \"infinite\"",
                                        "rail = \"finite\""));
  const Result off = raildyn({"freq", (dir / "off.toml").string(), "-o", (dir / "out").string()}, dir);
  EXPECT_EQ(off.code, 2);
  EXPECT_NE(off.err.find("freq.x = \"60.5 m\": wheel 'w1' would stand at x = 60.5 m, off the finite rail [0, 60] m"),
            std::string::npos)
      << off.err;
  // No [freq] table.
  const std::string no_freq = text.substr(0, text.find("\n[freq]\n"));
  write_text(dir / "nofreq.toml", no_freq);
  const Result nf = raildyn({"freq", (dir / "nofreq.toml").string(), "-o", (dir / "out").string()}, dir);
  EXPECT_EQ(nf.code, 2);
  EXPECT_NE(nf.err.find("missing required table [freq]"), std::string::npos) << nf.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
