// Tests of Monte-Carlo studies (`[study] samples = N`, docs/input.md §10.6):
// the samples get distinct seeds seed_start + r·N + s and give distinct
// results; the statistics in study.json / monte_carlo.csv /
// monte_carlo_psd.csv equal those computed here, independently, from the
// per-case tables (mean, std with n − 1, type-7 percentiles, Student-t
// interval); a seed gives byte-identical results whatever study it is in (and
// as `raildyn run --set irregularity.0.seed=…`); a sweep over
// irregularity.K.seed works without samples; sweeps and samples combine
// point-major; bad input gives exit 2 naming file:line:key; interrupted and
// resumed, threaded and MPI studies give byte-identical tables; `raildyn plot`
// draws the distribution and the mean PSD.
//
// Every study varies examples/seed002_corrugation_160.toml (vehicle D, track
// B, roughness, 160 km/h) shortened to 0.6 m of travel (540 steps of 2.5e-5 s)
// with 10 sinusoids per roughness band.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "../support/cli.hpp"
#include "raildyn/commands/study.hpp"
#include "raildyn/commands/study_mpi.hpp"
#include "raildyn/core/interrupt.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using raildyn::testing::partial_folders;
using raildyn::testing::read_text;
using raildyn::testing::Result;
using raildyn::testing::shell_quote;
using raildyn::testing::write_text;

const std::string kBase = std::string(RAILDYN_SOURCE_DIR) + "/examples/seed002_corrugation_160.toml";
const std::string kDip = std::string(RAILDYN_SOURCE_DIR) + "/examples/flagship_diff_dip.toml";

fs::path scratch() { return raildyn::testing::scratch("mc_"); }

Result raildyn(const std::vector<std::string>& args, const fs::path& dir) {
  return raildyn::testing::run_cli(args, dir);
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }
bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

/// The shortening of every case (540 steps, a PSD of 0.005 s segments).
const std::string kShort =
    "\n[study.set]\n"
    "solver.distance = \"0.6 m\"\n"
    "irregularity.0.per_band = 10\n"
    "postprocess.skip = \"0.1 m\"\n"
    "postprocess.psd_segment = \"0.005 s\"\n"
    "postprocess.lowpass_max = [1000]\n";

/// [study] on `base` with `extra` lines in [study], then the shortening.
std::string study_text(const std::string& extra, const std::string& base = kBase) {
  return "[study]\ntitle = \"monte carlo\"\nbase = \"" + base + "\"\n" + extra + kShort;
}

/// 1-based line of the first line of `text` containing `needle`.
int line_of(const std::string& text, const std::string& needle) {
  std::istringstream in(text);
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    if (contains(line, needle)) return n;
  }
  ADD_FAILURE() << "'" << needle << "' not in the study text";
  return 0;
}

json read_json(const fs::path& file) { return json::parse(read_text(file)); }

/// Runs the study `text` (written to dir/<name>.toml) into dir/<name>; expects exit 0.
fs::path run_study(const fs::path& dir, const std::string& text, const std::string& name,
                   const std::vector<std::string>& more = {}) {
  const fs::path file = dir / (name + ".toml"), out = dir / name;
  write_text(file, text);
  std::vector<std::string> args{"study", file.string(), "-o", out.string(), "-q"};
  args.insert(args.end(), more.begin(), more.end());
  const Result r = raildyn(args, dir);
  EXPECT_EQ(r.code, 0) << r.err;
  return out;
}

/// Writes `text` as dir/bad.toml and runs it; expects exit 2, nothing written; returns stderr.
std::string input_error(const fs::path& dir, const std::string& text, const std::vector<std::string>& more = {}) {
  const fs::path file = dir / "bad.toml", out = dir / "not_written";
  write_text(file, text);
  std::vector<std::string> args{"study", file.string(), "-o", out.string()};
  args.insert(args.end(), more.begin(), more.end());
  const Result r = raildyn(args, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(partial_folders(dir).empty());
  return r.err;
}

/// A CSV file as rows of named fields.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
};

Csv read_csv(const fs::path& file) {
  Csv c;
  std::istringstream in(read_text(file));
  std::string line;
  std::getline(in, line);
  std::stringstream hs(line);
  for (std::string f; std::getline(hs, f, ',');) c.header.push_back(f);
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
    if (!line.empty() && line.back() == ',') f.push_back("");
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < c.header.size() && i < f.size(); ++i) row[c.header[i]] = f[i];
    c.rows.push_back(row);
  }
  return c;
}

// Independent statistics (not the library's): mean, std (n − 1), type-7 percentile.
double mean_of(const std::vector<double>& x) {
  double s = 0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}
double std_of(const std::vector<double>& x) {
  const double m = mean_of(x);
  double s = 0;
  for (double v : x) s += (v - m) * (v - m);
  return std::sqrt(s / static_cast<double>(x.size() - 1));
}
double percentile_of(std::vector<double> x, double q) {
  std::sort(x.begin(), x.end());
  const double h = (static_cast<double>(x.size()) - 1) * q / 100;
  const auto j = static_cast<std::size_t>(std::floor(h));
  if (j + 1 >= x.size()) return x.back();
  return x[j] + (h - static_cast<double>(j)) * (x[j + 1] - x[j]);
}
// t(0.975, ν) for ν = 1 … 5 (scipy.stats.t.ppf).
const double kT975[] = {
    0, 12.706204736174698, 4.302652729749464, 3.182446305284263, 2.7764451051977934, 2.570581835636314};

void expect_rel(double got, double want, double tol, const std::string& what) {
  EXPECT_NEAR(got, want, tol * std::max(std::abs(want), 1e-300)) << what;
}

// ---------------------------------------------------------------------------
// Samples, seeds and statistics

/// The study shared by the MonteCarlo tests: 4 samples from seed 7 on 2 threads,
/// run once per test program (in the scratch folder of the first test that needs it).
class MonteCarlo : public ::testing::Test {
 protected:
  void SetUp() override {
    static const fs::path dir = scratch();
    static const fs::path out = run_study(dir, study_text("samples = 4\nseed_start = 7\n"), "mc", {"--threads", "2"});
    dir_ = &dir;
    out_ = &out;
    ASSERT_TRUE(fs::exists(out / "study.json"));
  }
  const fs::path* dir_ = nullptr;
  const fs::path* out_ = nullptr;
};

TEST_F(MonteCarlo, SamplesHaveDistinctSeedsAndDistinctResults) {
  const json doc = read_json(*out_ / "study.json");
  ASSERT_EQ(doc["cases"].size(), 4u);
  EXPECT_EQ(doc["samples"]["count"], 4);
  EXPECT_EQ(doc["samples"]["seed_start"], 7);
  EXPECT_EQ(doc["samples"]["seed_keys"], json::array({"irregularity.0.seed"}));
  std::set<double> pmax;
  for (int s = 0; s < 4; ++s) {
    const json& c = doc["cases"][s];
    SCOPED_TRACE(c.dump().substr(0, 300));
    EXPECT_EQ(c["status"], "ok");
    EXPECT_EQ(c["sample"], s);
    EXPECT_EQ(c["seeds"]["irregularity.0.seed"], 7 + s);
    EXPECT_EQ(c["label"], fmt::format("sample {} (seed {})", s, 7 + s));
    EXPECT_EQ(c["overrides"].back(), fmt::format("irregularity.0.seed={}", 7 + s));
    // The case ran with that seed: its effective input says so.
    const json summary = read_json(*out_ / c["folder"].get<std::string>() / "summary.json");
    EXPECT_EQ(summary["input"]["irregularity"][0]["seed"], 7 + s);
    pmax.insert(c["wheels"]["w1"]["max_contact_force_N"].get<double>());
  }
  EXPECT_EQ(pmax.size(), 4u) << "four seeds, four different P_max";
  // study.csv: the sample and its seed per row.
  const Csv csv = read_csv(*out_ / "study.csv");
  ASSERT_EQ(csv.rows.size(), 4u);
  for (int s = 0; s < 4; ++s) {
    EXPECT_EQ(csv.rows[s].at("sample"), std::to_string(s));
    EXPECT_EQ(csv.rows[s].at("irregularity.0.seed"), std::to_string(7 + s));
  }
  // The per-case files are there, as without samples.
  EXPECT_TRUE(fs::exists(*out_ / "cases/003/psd.csv"));
  EXPECT_TRUE(fs::exists(*out_ / "cases/003/timeseries.csv"));
}

TEST_F(MonteCarlo, StatisticsEqualThoseComputedFromTheCaseTable) {
  const json doc = read_json(*out_ / "study.json");
  const json& mc = doc["monte_carlo"];
  ASSERT_EQ(mc["points"].size(), 1u);
  const json& p = mc["points"][0];
  EXPECT_EQ(p["label"], "base");
  EXPECT_EQ(p["cases"], json::array({0, 3}));
  EXPECT_EQ(p["ok"], 4);
  ASSERT_EQ(p["wheels"].size(), 2u);  // w1 and w2 of vehicle D
  const Csv table = read_csv(*out_ / "study.csv"), stats = read_csv(*out_ / "monte_carlo.csv");
  ASSERT_EQ(stats.rows.size(), 4u);  // 2 wheels x {P_max, P_min}
  std::size_t row = 0;
  for (const auto& [w, ws] : p["wheels"].items())
    for (const char* q : {"max_contact_force_N", "min_contact_force_N"}) {
      SCOPED_TRACE(w + " " + q);
      // From study.json (full precision): to round-off.
      std::vector<double> x, xc;
      for (const json& c : doc["cases"]) x.push_back(c["wheels"][w][q].get<double>());
      for (const auto& r : table.rows) xc.push_back(std::stod(r.at(w + "_" + q)));
      const json& s = ws[q];
      EXPECT_EQ(s["samples"], 4);
      expect_rel(s["mean"].get<double>(), mean_of(x), 1e-14, "mean");
      expect_rel(s["std"].get<double>(), std_of(x), 1e-10, "std");
      expect_rel(s["p5"].get<double>(), percentile_of(x, 5), 1e-14, "p5");
      expect_rel(s["p50"].get<double>(), percentile_of(x, 50), 1e-14, "p50");
      expect_rel(s["p95"].get<double>(), percentile_of(x, 95), 1e-14, "p95");
      EXPECT_EQ(s["min"].get<double>(), *std::min_element(x.begin(), x.end()));
      EXPECT_EQ(s["max"].get<double>(), *std::max_element(x.begin(), x.end()));
      const double half = kT975[3] * std_of(x) / 2;
      expect_rel(s["ci95_low"].get<double>(), mean_of(x) - half, 1e-10, "ci95_low");
      expect_rel(s["ci95_high"].get<double>(), mean_of(x) + half, 1e-10, "ci95_high");
      EXPECT_LT(s["p5"].get<double>(), s["p95"].get<double>());
      // monte_carlo.csv (10 digits) against study.csv (10 digits).
      const auto& r = stats.rows.at(row++);
      EXPECT_EQ(r.at("point"), "0");
      EXPECT_EQ(r.at("wheel"), w);
      EXPECT_EQ(r.at("quantity"), q);
      EXPECT_EQ(r.at("samples"), "4");
      expect_rel(std::stod(r.at("mean")), mean_of(xc), 1e-9, "csv mean");
      expect_rel(std::stod(r.at("std")), std_of(xc), 1e-6, "csv std");  // a difference of 10-digit values
      expect_rel(std::stod(r.at("p5")), percentile_of(xc, 5), 1e-9, "csv p5");
      expect_rel(std::stod(r.at("p95")), percentile_of(xc, 95), 1e-9, "csv p95");
    }
}

TEST_F(MonteCarlo, MeanPsdAndItsBandEqualThoseOfTheCasesPsdFiles) {
  const json doc = read_json(*out_ / "study.json");
  const json& psd = doc["monte_carlo"]["points"][0]["psd"];
  EXPECT_EQ(psd["file"], "monte_carlo_psd.csv");
  EXPECT_EQ(psd["samples"], 4);
  EXPECT_EQ(doc["monte_carlo"]["files"]["psd"], "monte_carlo_psd.csv");
  std::vector<Csv> cases;
  for (int s = 0; s < 4; ++s) cases.push_back(read_csv(*out_ / fmt::format("cases/00{}/psd.csv", s)));
  const Csv mean = read_csv(*out_ / "monte_carlo_psd.csv");
  const std::size_t nf = cases[0].rows.size();
  ASSERT_GT(nf, 10u);
  EXPECT_EQ(psd["frequencies"].get<std::size_t>(), nf);
  ASSERT_EQ(mean.rows.size(), 2 * nf);  // w1 then w2
  std::size_t checked = 0;
  double peak = 0, peak_f = 0;
  for (std::size_t k = 0; k < mean.rows.size(); ++k) {
    const auto& r = mean.rows[k];
    const std::string w = r.at("wheel");
    ASSERT_EQ(w, k < nf ? "w1" : "w2");
    const std::size_t f = k % nf;
    std::vector<double> x;
    for (const Csv& c : cases) x.push_back(std::stod(c.rows[f].at("psd_F_" + w + "_N2_per_Hz")));
    EXPECT_EQ(r.at("f_Hz"), cases[0].rows[f].at("f_Hz"));
    expect_rel(std::stod(r.at("mean_N2_per_Hz")), mean_of(x), 1e-9, "mean PSD");
    expect_rel(std::stod(r.at("p5_N2_per_Hz")), percentile_of(x, 5), 1e-9, "p5 PSD");
    expect_rel(std::stod(r.at("p95_N2_per_Hz")), percentile_of(x, 95), 1e-9, "p95 PSD");
    const double half = kT975[3] * std_of(x) / 2;
    expect_rel(std::stod(r.at("ci95_high_N2_per_Hz")) - std::stod(r.at("ci95_low_N2_per_Hz")), 2 * half, 1e-8,
               "ci width");
    if (w == "w1" && f > 0 && mean_of(x) > peak) peak = mean_of(x), peak_f = std::stod(r.at("f_Hz"));
    ++checked;
  }
  EXPECT_EQ(checked, 2 * nf);
  expect_rel(psd["wheels"]["w1"]["peak_mean_N2_per_Hz"].get<double>(), peak, 1e-9, "peak of the mean PSD");
  EXPECT_NEAR(psd["wheels"]["w1"]["peak_f_Hz"].get<double>(), peak_f, 1e-6);
}

TEST_F(MonteCarlo, ASeedGivesByteIdenticalResultsInAnyStudyAndAsARun) {
  // Not scratch(): under ctest this test's scratch folder holds the shared study itself.
  const fs::path dir = *dir_ / "seed_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // The same study file on one thread: every table byte for byte.
  const fs::path again = dir / "again";
  const Result one =
      raildyn({"study", (*dir_ / "mc.toml").string(), "-o", again.string(), "-q", "--threads", "1"}, dir);
  ASSERT_EQ(one.code, 0) << one.err;
  for (const char* f : {"study.csv", "study.json", "monte_carlo.csv", "monte_carlo_psd.csv"})
    EXPECT_TRUE(read_text(again / f) == read_text(*out_ / f)) << f << " differs between 1 and 2 threads";
  // Another range that overlaps (seeds 9, 10): seed 9 is sample 0 there, sample 2 here.
  const fs::path other = run_study(dir, study_text("samples = 2\nseed_start = 9\n"), "other");
  EXPECT_EQ(read_text(other / "cases/000/timeseries.csv"), read_text(*out_ / "cases/002/timeseries.csv"));
  EXPECT_EQ(read_text(other / "cases/000/psd.csv"), read_text(*out_ / "cases/002/psd.csv"));
  // And `raildyn run` with that seed.
  const fs::path run = dir / "run";
  const Result r = raildyn({"run", kBase, "-o", run.string(), "-q", "--set", "solver.distance=\"0.6 m\"", "--set",
                            "irregularity.0.per_band=10", "--set", "postprocess.skip=\"0.1 m\"", "--set",
                            "postprocess.psd_segment=\"0.005 s\"", "--set", "postprocess.lowpass_max=[1000]", "--set",
                            "irregularity.0.seed=9"},
                           dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(read_text(run / "timeseries.csv"), read_text(*out_ / "cases/002/timeseries.csv"));
  EXPECT_EQ(read_text(run / "psd.csv"), read_text(*out_ / "cases/002/psd.csv"));
}

TEST_F(MonteCarlo, PlotDrawsTheDistributionAndTheMeanPsd) {
  const Result r = raildyn({"plot", out_->string(), "--dpi", "60", "-q"}, *dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const json index = read_json(*out_ / "figures/index.json");
  std::map<std::string, json> figs;
  for (const json& f : index["figures"]) figs[f["file"].get<std::string>()] = f;
  ASSERT_TRUE(figs.count("study_monte_carlo.png")) << index.dump(1);
  ASSERT_TRUE(figs.count("study_monte_carlo_psd.png")) << index.dump(1);
  for (const auto& [file, f] : figs) {
    const std::string bytes = read_text(*out_ / "figures" / file);
    EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << file;
    EXPECT_GT(bytes.size(), 5000u) << file;
  }
  // The figure marks the statistics of study.json.
  const json doc = read_json(*out_ / "study.json");
  const json& s = doc["monte_carlo"]["points"][0]["wheels"]["w1"]["max_contact_force_N"];
  const json& v = figs["study_monte_carlo.png"]["values"];
  EXPECT_EQ(v["samples"], 4);
  for (const char* k : {"mean", "p5", "p50", "p95"})
    EXPECT_EQ(v[std::string("w1_P_max_") + k + "_N"].get<double>(), s[k].get<double>()) << k;
  EXPECT_EQ(figs["study_monte_carlo_psd.png"]["values"]["samples"], 4);
}

// ---------------------------------------------------------------------------
// Sweeps over seeds, sweeps with samples, several roughness irregularities

TEST(MonteCarloStudy, SweepOverTheSeedWorksWithoutSamples) {
  const fs::path dir = scratch();
  const fs::path out =
      run_study(dir, study_text("") + "\n[[study.sweep]]\nkey = \"irregularity.0.seed\"\nvalues = [7, 8]\n", "sweep");
  const json doc = read_json(out / "study.json");
  ASSERT_EQ(doc["cases"].size(), 3u);
  EXPECT_FALSE(doc.contains("monte_carlo"));
  EXPECT_FALSE(fs::exists(out / "monte_carlo.csv"));
  EXPECT_EQ(doc["cases"][1]["label"], "irregularity.0.seed = 7");
  EXPECT_EQ(doc["cases"][1]["variation"]["irregularity.0.seed"]["value"], 7);
  const fs::path mc = run_study(dir, study_text("samples = 2\nseed_start = 7\n"), "mc");
  EXPECT_EQ(read_text(out / "cases/001/timeseries.csv"), read_text(mc / "cases/000/timeseries.csv"));
  EXPECT_EQ(read_text(out / "cases/002/timeseries.csv"), read_text(mc / "cases/001/timeseries.csv"));
}

TEST(MonteCarloStudy, EachPointOfASweepGetsTheSamples) {
  const fs::path dir = scratch();
  const fs::path out =
      run_study(dir,
                study_text("samples = 2\nwrite_timeseries = false\n") +
                    "\n[[study.sweep]]\nkey = \"vehicle.speed\"\nvalues = [\"100 km/h\", \"200 km/h\"]\n",
                "points", {"--threads", "2"});
  const json doc = read_json(out / "study.json");
  ASSERT_EQ(doc["cases"].size(), 6u);  // (base + 2 levels) x 2 samples, point-major
  const char* labels[] = {"base; sample 0 (seed 1)",
                          "base; sample 1 (seed 2)",
                          "vehicle.speed = 100 km/h; sample 0 (seed 1)",
                          "vehicle.speed = 100 km/h; sample 1 (seed 2)",
                          "vehicle.speed = 200 km/h; sample 0 (seed 1)",
                          "vehicle.speed = 200 km/h; sample 1 (seed 2)"};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(doc["cases"][i]["label"], labels[i]);
  const json& points = doc["monte_carlo"]["points"];
  ASSERT_EQ(points.size(), 3u);
  EXPECT_EQ(points[1]["label"], "vehicle.speed = 100 km/h");
  EXPECT_EQ(points[1]["cases"], json::array({2, 3}));
  EXPECT_EQ(points[2]["cases"], json::array({4, 5}));
  // Each point's statistics are over its own samples only.
  for (int p = 0; p < 3; ++p) {
    std::vector<double> x;
    for (int s = 0; s < 2; ++s)
      x.push_back(doc["cases"][2 * p + s]["wheels"]["w1"]["max_contact_force_N"].get<double>());
    expect_rel(points[p]["wheels"]["w1"]["max_contact_force_N"]["mean"].get<double>(), mean_of(x), 1e-14, "mean");
  }
  EXPECT_EQ(read_csv(out / "monte_carlo.csv").rows.size(), 12u);  // 3 points x 2 wheels x 2 quantities
}

/// The base file with a second roughness (irregularity.1) and a dip (irregularity.2).
fs::path three_irregularities(const fs::path& dir) {
  const fs::path file = dir / "three.toml";
  std::string text = read_text(kBase);
  text = raildyn::testing::replaced(text, "spectrum_file = \"data/",
                                    "spectrum_file = \"" + std::string(RAILDYN_SOURCE_DIR) + "/examples/data/");
  text +=
      "\n[[irregularity]]\ntype = \"roughness\"\nspectrum = \"iso3095\"\nwavelength_min = \"20 mm\"\nper_band = 5\n"
      "\n[[irregularity]]\ntype = \"cosine_dip\"\ndepth = \"0.1 mm\"\nlength = \"40 mm\"\nstart = \"4.2 m\"\n";
  write_text(file, text);
  return file;
}

TEST(MonteCarloStudy, EveryRoughnessGetsItsOwnSeedsOrTheOneNamed) {
  const fs::path dir = scratch();
  const std::string base = three_irregularities(dir).string();
  const fs::path all =
      run_study(dir, study_text("samples = 3\nseed_start = 10\nwrite_timeseries = false\n", base), "all");
  const json a = read_json(all / "study.json");
  EXPECT_EQ(a["samples"]["seed_keys"], json::array({"irregularity.0.seed", "irregularity.1.seed"}));
  for (int s = 0; s < 3; ++s) {
    EXPECT_EQ(a["cases"][s]["seeds"]["irregularity.0.seed"], 10 + s);
    EXPECT_EQ(a["cases"][s]["seeds"]["irregularity.1.seed"], 13 + s);  // seed_start + 1·N + s
    EXPECT_EQ(a["cases"][s]["label"], fmt::format("sample {} (seeds {}, {})", s, 10 + s, 13 + s));
  }
  const fs::path one =
      run_study(dir, study_text("samples = 2\nseed_irregularity = 1\nwrite_timeseries = false\n", base), "one");
  const json o = read_json(one / "study.json");
  EXPECT_EQ(o["samples"]["seed_keys"], json::array({"irregularity.1.seed"}));
  EXPECT_EQ(o["cases"][1]["seeds"], json({{"irregularity.1.seed", 2}}));
  const json in = read_json(one / "cases/001/summary.json")["input"]["irregularity"];
  EXPECT_EQ(in[0]["seed"], 2002);  // the base file's seed, not sampled
  EXPECT_EQ(in[1]["seed"], 2);

  // Not a roughness, and out of range.
  std::string text = study_text("samples = 2\nseed_irregularity = 2\n", base);
  std::string err = input_error(dir, text);
  EXPECT_TRUE(contains(err, "bad.toml:" + std::to_string(line_of(text, "seed_irregularity")) +
                                ": study.seed_irregularity = 2: irregularity.2 of the base case"))
      << err;
  EXPECT_TRUE(contains(err, "is not of type \"roughness\"")) << err;
  text = study_text("samples = 2\nseed_irregularity = 5\n", base);
  err = input_error(dir, text);
  EXPECT_TRUE(contains(err, "study.seed_irregularity = 5: the base case")) << err;
  EXPECT_TRUE(contains(err, "has 3 [[irregularity]] tables")) << err;
}

// ---------------------------------------------------------------------------
// Bad input: exit 2, file:line: key, nothing written

TEST(MonteCarloStudy, BadSampleCountsAreInputErrorsNamingTheLine) {
  const fs::path dir = scratch();
  for (const std::string bad : {"0", "-3", "2.5", "\"4\"", "100001"}) {
    SCOPED_TRACE(bad);
    const std::string text = study_text("samples = " + bad + "\n");
    const std::string err = input_error(dir, text);
    EXPECT_TRUE(starts_with(err, "raildyn: error: " + (dir / "bad.toml").string() + ":" +
                                     std::to_string(line_of(text, "samples =")) + ": study.samples = "))
        << err;
  }
  EXPECT_TRUE(contains(input_error(dir, study_text("samples = 0\n")), "must be in [1, 100000]"));
  EXPECT_TRUE(contains(input_error(dir, study_text("samples = 2.5\n")), "expected an integer number of Monte-Carlo"));
}

TEST(MonteCarloStudy, SamplesNeedARoughness) {
  const fs::path dir = scratch();
  const std::string text = "[study]\nbase = \"" + kDip + "\"\nsamples = 4\n";
  const std::string err = input_error(dir, text);
  EXPECT_TRUE(starts_with(err, "raildyn: error: " + (dir / "bad.toml").string() +
                                   ":3: study.samples = 4: the base "
                                   "case"))
      << err;
  EXPECT_TRUE(contains(err, "has no [[irregularity]] of type \"roughness\"")) << err;
}

TEST(MonteCarloStudy, SeedRangeBeyondTheLargestSeedIsAnError) {
  const fs::path dir = scratch();
  const std::string text = study_text("samples = 3\nseed_start = 9223372036854775806\n");
  const std::string err = input_error(dir, text);
  EXPECT_TRUE(contains(err, "bad.toml:" + std::to_string(line_of(text, "seed_start")) +
                                ": study.seed_start = 9223372036854775806: the samples need the seeds"))
      << err;
  // The last seed itself is allowed: 2 samples from 2^63 - 2 end at 2^63 - 1.
  const fs::path file = dir / "edge.toml";
  write_text(file, study_text("samples = 2\nseed_start = 9223372036854775806\n"));
  const Result r = raildyn({"study", file.string(), "--dry-run"}, dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "case 1: sample 1 (seed 9223372036854775807)")) << r.out;
  for (const std::string bad : {"-1", "1.5", "\"7\""}) {
    SCOPED_TRACE(bad);
    const std::string t = study_text("samples = 2\nseed_start = " + bad + "\n");
    EXPECT_TRUE(contains(input_error(dir, t),
                         "bad.toml:" + std::to_string(line_of(t, "seed_start")) + ": study.seed_start = "));
  }
}

TEST(MonteCarloStudy, SeedKeysOnlyWithSamples) {
  const fs::path dir = scratch();
  const std::string text = study_text("seed_start = 3\n");
  const std::string err = input_error(dir, text);
  EXPECT_TRUE(contains(err, "bad.toml:" + std::to_string(line_of(text, "seed_start")) +
                                ": study.seed_start = 3: only with study.samples"))
      << err;
}

TEST(MonteCarloStudy, ASampledSeedIsNeitherFixedNorSwept) {
  const fs::path dir = scratch();
  std::string text = study_text("samples = 2\n") + "\n[[study.sweep]]\nkey = \"irregularity.0.seed\"\nvalues = [7]\n";
  std::string err = input_error(dir, text);
  EXPECT_TRUE(contains(err, "bad.toml:" + std::to_string(line_of(text, "key = \"irregularity.0.seed\"")) +
                                ": key = \"irregularity.0.seed\": the Monte-Carlo samples vary irregularity.0.seed"))
      << err;
  text = study_text("samples = 2\n") + "irregularity.0.seed = 5\n";
  err = input_error(dir, text);
  EXPECT_TRUE(contains(err, "bad.toml:" + std::to_string(line_of(text, "irregularity.0.seed = 5")) +
                                ": [study.set] irregularity.0.seed: the Monte-Carlo samples vary"))
      << err;
  err = input_error(dir, study_text("samples = 2\n"), {"--set", "irregularity.0.seed=5"});
  EXPECT_TRUE(contains(err, "--set irregularity.0.seed: the Monte-Carlo samples vary irregularity.0.seed")) << err;
}

// ---------------------------------------------------------------------------
// Interrupted and resumed; MPI

TEST(MonteCarloStudy, ResumedStudyGivesByteIdenticalTables) {
  const fs::path dir = scratch();
  const fs::path file = dir / "study.toml", full = dir / "full", part = dir / "part";
  write_text(file, study_text("samples = 4\nwrite_timeseries = false\n"));
  const Result all = raildyn({"study", file.string(), "-o", full.string(), "-q", "--threads", "1"}, dir);
  ASSERT_EQ(all.code, 0) << all.err;

  raildyn::StudyRequest request;
  request.study_file = file.string();
  request.output = part.string();
  request.threads = 1;
  request.progress = [](std::size_t done, std::size_t) {
    if (done == 2) raildyn::request_stop();
  };
  const raildyn::StudyResult stopped = raildyn::execute_study(raildyn::prepare_study(request), request);
  raildyn::clear_stop();
  ASSERT_TRUE(stopped.interrupted());
  // The statistics of the interrupted study are over the samples that finished.
  const json doc = read_json(part / "study.json");
  EXPECT_EQ(doc["monte_carlo"]["points"][0]["ok"], 2);
  EXPECT_EQ(doc["monte_carlo"]["points"][0]["psd"]["samples"], 2);

  const Result r = raildyn({"study", "--resume", part.string(), "-q"}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"study.csv", "study.json", "monte_carlo.csv", "monte_carlo_psd.csv"})
    EXPECT_EQ(read_text(part / f), read_text(full / f)) << f;
}

TEST(MonteCarloStudy, MpiStudyGivesByteIdenticalTables) {
  if (!raildyn::mpi_built()) GTEST_SKIP() << "raildyn built without MPI";
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) GTEST_SKIP() << "mpirun not installed";
  const fs::path dir = scratch();
  const fs::path file = dir / "study.toml";
  write_text(file, study_text("samples = 3\nwrite_timeseries = false\n"));
  const Result one = raildyn({"study", file.string(), "-o", (dir / "threads").string(), "-q", "--threads", "1"}, dir);
  ASSERT_EQ(one.code, 0) << one.err;
  std::string cmd =
      "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 mpirun "
      "--oversubscribe" +
      std::string(::geteuid() == 0 ? " --allow-run-as-root" : "") + " -np 2 " + shell_quote(RAILDYN_CLI) + " study " +
      shell_quote(file.string()) + " -o " + shell_quote((dir / "mpi").string()) + " -q </dev/null >/dev/null 2>" +
      shell_quote((dir / "mpi_err.txt").string());
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read_text(dir / "mpi_err.txt");
  for (const char* f : {"study.csv", "study.json", "monte_carlo.csv", "monte_carlo_psd.csv"})
    EXPECT_EQ(read_text(dir / "mpi" / f), read_text(dir / "threads" / f)) << f;
}

}  // namespace
