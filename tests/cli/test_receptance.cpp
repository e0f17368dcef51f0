// Tests of `raildyn receptance` run through the binary (docs/input.md §8):
// the seed-002 example (files, columns, grid, the resonances as a regression
// check and the pinned–pinned peak against docs/validation.md), reciprocity,
// mobility/accelerance as exact multiples of the receptance, the static limit,
// thread-count independence bit for bit, bad input (exit 2, file:line,
// nothing written), and the EN 15461 decay rate (decay_rate.csv).
//
// Each test works in its own folder under $RAILDYN_TEST_TMP.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "raildyn/io/case_reader.hpp"
#include "raildyn/solver/periodic_track.hpp"
#include "raildyn/track/track.hpp"

#include "../support/cli.hpp"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const std::string kExample = std::string(RAILDYN_SOURCE_DIR) + "/examples/seed002_track_receptance.toml";
const std::string kFlagship = std::string(RAILDYN_SOURCE_DIR) + "/examples/flagship_diff_dip.toml";

using raildyn::testing::read_text;
using raildyn::testing::replaced;
using raildyn::testing::Result;
using raildyn::testing::write_text;

fs::path scratch() { return raildyn::testing::scratch("receptance_"); }

Result raildyn(const std::vector<std::string>& args, const fs::path& dir) {
  return raildyn::testing::run_cli(args, dir);
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

/// A CSV file with a header row: columns by name.
struct Csv {
  std::vector<std::string> header;
  std::map<std::string, std::vector<double>> col;
  std::size_t rows = 0;
};

Csv read_csv(const fs::path& file) {
  Csv c;
  std::istringstream in(read_text(file));
  std::string line;
  if (!std::getline(in, line)) {
    ADD_FAILURE() << file << " is empty";
    return c;
  }
  std::stringstream h(line);
  for (std::string name; std::getline(h, name, ',');) c.header.push_back(name);
  while (std::getline(in, line)) {
    std::stringstream r(line);
    std::size_t k = 0;
    for (std::string v; std::getline(r, v, ','); ++k) {
      if (k >= c.header.size()) {
        ADD_FAILURE() << file << ": too many values in row " << c.rows + 1;
        break;
      }
      c.col[c.header[k]].push_back(std::stod(v));
    }
    EXPECT_EQ(k, c.header.size()) << file << ": row " << c.rows + 1;
    ++c.rows;
  }
  return c;
}

/// Runs `raildyn receptance` on `case_file` into dir/name; returns the summary.
json run_ok(const std::string& case_file, const fs::path& dir, const std::string& name,
            const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args{"receptance", case_file, "-o", (dir / name).string(), "-q"};
  args.insert(args.end(), extra.begin(), extra.end());
  const Result r = raildyn(args, dir);
  EXPECT_EQ(r.code, 0) << r.err;
  if (r.code != 0) return json();
  return json::parse(read_text(dir / name / "summary.json"));
}

const json* frf(const json& s, const std::string& name) {
  for (const auto& f : s["frfs"])
    if (f["name"] == name) return &f;
  ADD_FAILURE() << "no FRF " << name;
  return nullptr;
}

std::vector<double> peak_frequencies(const json& s, const std::string& name, const std::string& q = "receptance",
                                     const std::string& which = "peaks") {
  std::vector<double> f;
  if (const json* o = frf(s, name))
    for (const auto& p : (*o)[which][q]) f.push_back(p["f_Hz"].get<double>());
  return f;
}

const std::string kAll = "receptance.quantity=[\"receptance\", \"mobility\", \"accelerance\"]";

// ---------------------------------------------------------------------------
// The seed-002 example

TEST(Receptance, SeedExampleWritesTheRequestedFilesAndColumns) {
  const fs::path dir = scratch();
  const Result r = raildyn({"receptance", kExample, "-o", (dir / "out").string()}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("midspan: receptance peaks"), std::string::npos) << r.out;
  std::set<std::string> files;
  for (const auto& e : fs::directory_iterator(dir / "out")) files.insert(e.path().filename().string());
  EXPECT_EQ(files, (std::set<std::string>{"summary.json", "receptance.csv", "accelerance.csv", ".raildyn-output"}));

  const Csv c = read_csv(dir / "out" / "receptance.csv");
  ASSERT_EQ(c.rows, 400u);
  ASSERT_GE(c.header.size(), 9u);
  EXPECT_EQ(c.header[0], "f_Hz");
  const std::vector<std::string> first{"sleeper_abs_m_per_N", "sleeper_phase_rad", "sleeper_re_m_per_N",
                                       "sleeper_im_m_per_N", "sleeper_to_midspan_abs_m_per_N"};
  EXPECT_TRUE(std::equal(first.begin(), first.end(), c.header.begin() + 1));
  EXPECT_EQ(c.header.size(), 1u + 4 * 4);  // 2 direct + 2 transfer FRFs
  EXPECT_TRUE(c.col.count("midspan_to_sleeper_im_m_per_N"));
  const Csv a = read_csv(dir / "out" / "accelerance.csv");
  EXPECT_TRUE(a.col.count("midspan_abs_m_per_s2_per_N"));
  EXPECT_TRUE(a.col.count("sleeper_to_midspan_phase_rad"));

  // Logarithmic grid 10 Hz … 3 kHz.
  const auto& f = c.col.at("f_Hz");
  EXPECT_EQ(f.front(), 10.0);
  EXPECT_EQ(f.back(), 3000.0);
  for (std::size_t i = 1; i < f.size(); ++i) EXPECT_NEAR(f[i] / f[i - 1], std::pow(300.0, 1.0 / 399), 1e-12);

  const json s = json::parse(read_text(dir / "out" / "summary.json"));
  EXPECT_EQ(s["command"], "receptance");
  EXPECT_EQ(s["points"][0]["name"], "sleeper");
  EXPECT_NEAR(s["points"][0]["x_m"].get<double>(), 49.5 * 0.65, 1e-12);  // sleeper 50, counted from 1
  EXPECT_NEAR(s["points"][1]["x_m"].get<double>(), 50 * 0.65, 1e-12);    // midspan 50 = centre of the rail
  EXPECT_EQ(s["frequencies"]["count"], 400);
  EXPECT_EQ(s["dofs"], 1298);
  EXPECT_GT(s["wall_s"].get<double>(), 0.0);
  EXPECT_EQ(s["frfs"].size(), 4u);
  EXPECT_EQ(s["notes"].size(), 1u);  // f_max = 3 kHz has 5.4 elements per wavelength: a note
}

TEST(Receptance, SeedExampleResonancesAreStable) {
  // Regression of docs/validation.md "Track receptance (seed 002 track A)":
  // full track on ballast, rail on pads, pinned–pinned (mid-span only).
  const fs::path dir = scratch();
  const json s = run_ok(kExample, dir, "out");
  ASSERT_FALSE(s.is_null());
  const std::map<std::string, std::vector<double>> expected{
      {"sleeper", {107.3, 306.9, 1138.7}}, {"midspan", {106.6, 307.0, 945.5}}, {"sleeper_to_midspan", {108.7, 316.1}}};
  for (const auto& [name, fe] : expected) {
    const auto got = peak_frequencies(s, name);
    ASSERT_EQ(got.size(), fe.size()) << name;
    for (std::size_t i = 0; i < fe.size(); ++i) EXPECT_NEAR(got[i], fe[i], 0.005 * fe[i]) << name << " peak " << i;
  }
  // The pinned–pinned peak at mid-span against the Timoshenko frequency
  // equation (944 Hz, docs/validation.md), and the antiresonance above the
  // sleeper near it (seed 004).
  EXPECT_NEAR(peak_frequencies(s, "midspan")[2], 944.0, 0.01 * 944);
  const auto troughs = peak_frequencies(s, "sleeper", "receptance", "troughs");
  EXPECT_TRUE(std::any_of(troughs.begin(), troughs.end(), [](double f) { return std::abs(f - 944) < 60; }));
}

TEST(Receptance, TransferReceptanceIsReciprocal) {
  const fs::path dir = scratch();
  ASSERT_FALSE(run_ok(kExample, dir, "out").is_null());
  const Csv c = read_csv(dir / "out" / "receptance.csv");
  const auto &re_ab = c.col.at("sleeper_to_midspan_re_m_per_N"), &im_ab = c.col.at("sleeper_to_midspan_im_m_per_N");
  const auto &re_ba = c.col.at("midspan_to_sleeper_re_m_per_N"), &im_ba = c.col.at("midspan_to_sleeper_im_m_per_N");
  for (std::size_t k = 0; k < c.rows; ++k) {
    const double scale = std::hypot(re_ab[k], im_ab[k]);
    EXPECT_LT(std::hypot(re_ab[k] - re_ba[k], im_ab[k] - im_ba[k]), 1e-9 * scale) << "row " << k;
  }
}

TEST(Receptance, MobilityAndAccelerancesAreExactMultiplesOfTheReceptance) {
  const fs::path dir = scratch();
  ASSERT_FALSE(run_ok(kExample, dir, "out", {"--set", kAll}).is_null());
  const Csv r = read_csv(dir / "out" / "receptance.csv"), m = read_csv(dir / "out" / "mobility.csv"),
            a = read_csv(dir / "out" / "accelerance.csv");
  ASSERT_EQ(r.rows, 400u);
  ASSERT_EQ(m.rows, r.rows);
  ASSERT_EQ(a.rows, r.rows);
  for (const std::string n : {"sleeper", "midspan", "sleeper_to_midspan"}) {
    const auto &re = r.col.at(n + "_re_m_per_N"), &im = r.col.at(n + "_im_m_per_N");
    const auto &mre = m.col.at(n + "_re_m_per_s_per_N"), &mim = m.col.at(n + "_im_m_per_s_per_N");
    const auto &are = a.col.at(n + "_re_m_per_s2_per_N"), &aim = a.col.at(n + "_im_m_per_s2_per_N");
    const auto& mabs = m.col.at(n + "_abs_m_per_s_per_N");
    for (std::size_t k = 0; k < r.rows; ++k) {
      const double w = 2 * std::numbers::pi * r.col.at("f_Hz")[k];
      EXPECT_EQ(mre[k], -w * im[k]);  // i w (re + i im)
      EXPECT_EQ(mim[k], w * re[k]);
      EXPECT_EQ(are[k], -(w * w) * re[k]);  // -w^2 (re + i im)
      EXPECT_EQ(aim[k], -(w * w) * im[k]);
      EXPECT_NEAR(mabs[k], w * std::hypot(re[k], im[k]), 1e-14 * mabs[k]);
    }
  }
  // Peaks of the mobility lie above those of the receptance (|H| multiplied by w).
  const json s = json::parse(read_text(dir / "out" / "summary.json"));
  const auto pr = peak_frequencies(s, "midspan", "receptance"), pm = peak_frequencies(s, "midspan", "mobility");
  ASSERT_FALSE(pm.empty());
  EXPECT_GT(pm.back(), pr.back() * 0.999);
}

TEST(Receptance, LinearGridFromZeroStartsAtTheStaticDeflection) {
  const fs::path dir = scratch();
  const std::vector<std::string> sets{"--set", "receptance.spacing=linear",
                                      "--set", "receptance.f_min=0",
                                      "--set", "receptance.f_max=100",
                                      "--set", "receptance.count=11",
                                      "--set", kAll};
  ASSERT_FALSE(run_ok(kExample, dir, "out", sets).is_null());
  const Csv r = read_csv(dir / "out" / "receptance.csv"), m = read_csv(dir / "out" / "mobility.csv");
  ASSERT_EQ(r.rows, 11u);
  for (std::size_t k = 0; k < r.rows; ++k) EXPECT_NEAR(r.col.at("f_Hz")[k], 10.0 * k, 1e-12);

  // The static deflection from K alone (Cholesky), for the same track and points.
  std::vector<std::string> overrides;
  for (std::size_t i = 1; i < sets.size(); i += 2) overrides.push_back(sets[i]);
  const raildyn::LoadedTrackCase c = raildyn::load_track_case(kExample, overrides);
  const raildyn::Track t(c.track);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> k(t.stiffness());
  auto deflection = [&](double xf, double xr) {
    const raildyn::RailInterpolation f = t.rail_at(xf), p = t.rail_at(xr);
    Eigen::VectorXd load = Eigen::VectorXd::Zero(t.dofs());
    for (int i = 0; i < 4; ++i)
      if (f.dofs[i] >= 0) load[f.dofs[i]] += f.w[i];
    return t.rail_value(k.solve(load), p) + t.bubble(p, f);
  };
  const double xs = 49.5 * 0.65, xm = 50 * 0.65;
  const std::vector<std::pair<std::string, double>> cases{
      {"sleeper", deflection(xs, xs)}, {"midspan", deflection(xm, xm)}, {"sleeper_to_midspan", deflection(xs, xm)}};
  for (const auto& [n, st] : cases) {
    EXPECT_NEAR(r.col.at(n + "_re_m_per_N")[0], st, 1e-10 * st) << n;
    EXPECT_EQ(r.col.at(n + "_im_m_per_N")[0], 0.0) << n;
    EXPECT_EQ(r.col.at(n + "_phase_rad")[0], 0.0) << n;
    EXPECT_EQ(m.col.at(n + "_abs_m_per_s_per_N")[0], 0.0) << n;
  }
  // Seed-002 track A: ≈ 8.3e-9 m/N above a sleeper, mid-span slightly more flexible.
  EXPECT_NEAR(cases[0].second, 8.3e-9, 0.5e-9);
  EXPECT_GT(cases[1].second, cases[0].second);
}

TEST(Receptance, DirectPairsOnly) {
  const fs::path dir = scratch();
  ASSERT_FALSE(run_ok(kExample, dir, "out", {"--set", "receptance.pairs=direct"}).is_null());
  const Csv c = read_csv(dir / "out" / "receptance.csv");
  EXPECT_EQ(c.header.size(), 1u + 2 * 4);
  EXPECT_TRUE(c.col.count("midspan_abs_m_per_N"));
  EXPECT_FALSE(c.col.count("sleeper_to_midspan_abs_m_per_N"));
}

TEST(Receptance, ThreadCountDoesNotChangeASingleBit) {
  const fs::path dir = scratch();
  const json one = run_ok(kExample, dir, "one", {"--threads", "1", "--set", kAll});
  const json two = run_ok(kExample, dir, "two", {"--threads", "2", "--set", kAll});
  const json three = run_ok(kExample, dir, "three", {"--threads", "3", "--set", kAll});
  ASSERT_FALSE(one.is_null() || two.is_null() || three.is_null());
  for (const std::string f : {"receptance.csv", "mobility.csv", "accelerance.csv"}) {
    const std::string a = read_text(dir / "one" / f);
    EXPECT_FALSE(a.empty());
    EXPECT_TRUE(a == read_text(dir / "two" / f)) << f << " differs between 1 and 2 threads";
    EXPECT_TRUE(a == read_text(dir / "three" / f)) << f << " differs between 1 and 3 threads";
  }
  EXPECT_EQ(one["threads"], 1);
  EXPECT_EQ(two["threads"], 2);
  auto strip = [](json s) {
    s.erase("wall_s");
    s.erase("threads");
    return s;
  };
  EXPECT_EQ(strip(one), strip(two));
  EXPECT_EQ(strip(one), strip(three));
}

// ---------------------------------------------------------------------------
// Sharing a case file with `raildyn run`

TEST(Receptance, VehicleSectionsAreIgnoredWithANoteAndRunIgnoresReceptance) {
  const fs::path dir = scratch();
  const fs::path both = dir / "both.toml";
  write_text(both, read_text(kFlagship) +
                       "\n[receptance]\nf_min = \"10 Hz\"\nf_max = \"2 kHz\"\ncount = 50\nexcitation = [\"dip\"]\n"
                       "\n[[receptance.point]]\nname = \"dip\"\nx = \"29.9 m\"\n");
  const Result r = raildyn({"receptance", both.string(), "-o", (dir / "out").string(), "-q"}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("raildyn: note: this command uses only [track] (and [receptance]); [vehicle], "
                       "[contact], [[irregularity]], [solver], [output] ignored"),
            std::string::npos)
      << r.err;
  const json s = json::parse(read_text(dir / "out" / "summary.json"));
  EXPECT_FALSE(s["input"].contains("vehicle"));
  EXPECT_TRUE(s["input"].contains("receptance"));
  EXPECT_EQ(read_csv(dir / "out" / "receptance.csv").rows, 50u);

  const Result run =
      raildyn({"run", both.string(), "-o", (dir / "run").string(), "-q", "--set", "solver.distance=0.1 m"}, dir);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.err.find("raildyn: note: [receptance] is used by `raildyn receptance` only"), std::string::npos)
      << run.err;

  // ... but `run` still checks it.
  const Result bad = raildyn(
      {"run", both.string(), "-o", (dir / "bad").string(), "-q", "--set", "receptance.excitation=[\"nowhere\"]"}, dir);
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_NE(bad.err.find("unknown value 'nowhere' (valid: dip)"), std::string::npos) << bad.err;
}

// ---------------------------------------------------------------------------
// Bad input: exit 2, file:line, nothing written

TEST(Receptance, BadInputExitsWith2NamingFileAndLine) {
  const fs::path dir = scratch();
  const std::string text = read_text(kExample);
  struct Bad {
    std::string from, to, message;
  };
  const std::vector<Bad> cases{
      {"excitation = [\"sleeper\", \"midspan\"]", "excitation = [\"sleeper\", \"mid\"]",
       "receptance.excitation: unknown value 'mid' (valid: sleeper, midspan)"},
      {"f_min = \"10 Hz\"", "f_min = \"3 kHz\"", "receptance.f_min = \"3 kHz\": must be below f_max = 3000 Hz"},
      {"f_min = \"10 Hz\"", "f_min = \"5 kHz\"", "receptance.f_min = \"5 kHz\": must be below f_max = 3000 Hz"},
      {"count = 400", "count = 0", "receptance.count = 0: must be an integer in [2, 1000000]"},
      {"count = 400", "count = 1", "receptance.count = 1: must be an integer in [2, 1000000]"},
      {"at = \"midspan 50\"", "x = \"65.5 m\"", "receptance.point.1.x = \"65.5 m\": must lie on the rail [0, 65] m"},
      {"at = \"midspan 50\"", "x = -1", "receptance.point.1.x = -1: must lie on the rail [0, 65] m"},
      {"at = \"midspan 50\"", "at = \"sleeper 101\"", "sleeper 101 does not exist: the track has 100 sleepers"},
      {"at = \"midspan 50\"", "at = \"midspan 100\"", "midspan 100 does not exist"},
      {"at = \"midspan 50\"", "at = \"middle 50\"", "expected \"sleeper K\" (K = 1 … 100), \"midspan K\""},
      {"at = \"midspan 50\"", "at = \"rail end right\"", "is the right rail end, which is clamped (track.ends)"},
      {"f_max = \"3 kHz\"", "f_max = \"6 kHz\"",
       "receptance.f_max = \"6 kHz\": the rail mesh cannot resolve this frequency"},
      {"spacing = \"log\"", "spacing = \"logarithmic\"", "receptance.spacing = \"logarithmic\": unknown value"},
      {"count = 400", "count = 400\npeak_prominance = 1",
       "receptance.peak_prominance: unknown key (did you mean 'peak_prominence'?"},
      {"quantity = [\"receptance\", \"accelerance\"]", "quantity = [\"receptance\", \"velocity\"]",
       "unknown value 'velocity' (valid: receptance, mobility, accelerance)"},
      {"name = \"midspan\"", "name = \"sleeper\"", "receptance.point.1.name = \"sleeper\": is used by another point"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Bad& b = cases[i];
    SCOPED_TRACE(b.to);
    const fs::path bad = dir / ("bad" + std::to_string(i) + ".toml");
    write_text(bad, replaced(text, b.from, b.to));
    const fs::path out = dir / ("out" + std::to_string(i));
    const Result r = raildyn({"receptance", bad.string(), "-o", out.string()}, dir);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_TRUE(starts_with(r.err, "raildyn: error: " + bad.string() + ":")) << r.err;
    const std::string after = r.err.substr(std::min(r.err.size(), ("raildyn: error: " + bad.string() + ":").size()));
    EXPECT_TRUE(!after.empty() && std::isdigit(static_cast<unsigned char>(after[0]))) << "no line number: " << r.err;
    EXPECT_NE(r.err.find(b.message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_EQ(r.out, "");
  }
}

TEST(Receptance, CaseWithoutReceptanceTableOrPointsIsRejected) {
  const fs::path dir = scratch();
  const Result r = raildyn({"receptance", kFlagship, "-o", (dir / "out").string()}, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("missing required table [receptance]"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));

  const fs::path none = dir / "none.toml";
  std::string text = read_text(kExample);
  write_text(none, text.substr(0, text.find("[[receptance.point]]")));
  const Result p = raildyn({"receptance", none.string(), "-o", (dir / "out").string()}, dir);
  EXPECT_EQ(p.code, 2) << p.err;
  EXPECT_NE(p.err.find("missing required key 'point'"), std::string::npos) << p.err;
}

TEST(Receptance, ExistingOutputFolderNeedsForceAndBadThreadsAreRejected) {
  const fs::path dir = scratch();
  fs::create_directories(dir / "out");
  const Result r = raildyn({"receptance", kExample, "-o", (dir / "out").string()}, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("the output folder exists"), std::string::npos) << r.err;
  const Result t = raildyn({"receptance", kExample, "-o", (dir / "t").string(), "--threads", "0"}, dir);
  EXPECT_EQ(t.code, 2) << t.err;
  EXPECT_FALSE(fs::exists(dir / "t"));
  // A folder not written by raildyn (no .raildyn-output marker) needs the loud flag (docs/errors.md "--force").
  const Result f = raildyn({"receptance", kExample, "-o", (dir / "out").string(), "--force-delete-foreign", "-q"}, dir);
  EXPECT_EQ(f.code, 0) << f.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "receptance.csv"));
}

// ---------------------------------------------------------------------------
// Track decay rate (EN 15461; docs/input.md §8.2, docs/validation.md)

TEST(Receptance, DecayRateCsvFiniteAndInfiniteTrack) {
  const fs::path dir = scratch();
  const json fin = run_ok(kExample, dir, "fin", {"--set", "receptance.decay_rate=true"});
  const json inf = run_ok(kExample, dir, "inf",
                          {"--set", "receptance.decay_rate=true", "--set", "receptance.decay_track=\"infinite\""});
  ASSERT_TRUE(fin.contains("decay_rate"));
  ASSERT_TRUE(inf.contains("decay_rate"));
  EXPECT_EQ(fin["files"].back(), "decay_rate.csv");
  // 100-bay track: the range (66 L = 42.9 m) is centred, excitation at mid-span 17 (x = 11.05 m).
  EXPECT_EQ(fin["decay_rate"]["excitation"], "midspan 17");
  EXPECT_DOUBLE_EQ(fin["decay_rate"]["x_excitation_m"].get<double>(), 17 * 0.65);
  EXPECT_EQ(fin["decay_rate"]["distances_m"].size(), 25u);

  const Csv a = read_csv(dir / "fin" / "decay_rate.csv"), b = read_csv(dir / "inf" / "decay_rate.csv");
  EXPECT_EQ(a.header, (std::vector<std::string>{"f_centre_Hz", "f_nominal_Hz", "decay_rate_dB_per_m"}));
  ASSERT_EQ(a.rows, 15u);  // nominal 100 Hz … 2.5 kHz (decay_f_max = f_max = 3 kHz)
  ASSERT_EQ(b.rows, a.rows);
  EXPECT_EQ(a.col.at("f_nominal_Hz").front(), 100);
  EXPECT_EQ(a.col.at("f_nominal_Hz")[10], 1000);
  EXPECT_EQ(a.col.at("f_nominal_Hz").back(), 2500);
  for (std::size_t k = 0; k < a.rows; ++k) {
    // End reflections of the 65 m track are ≥ 2 × 11 m × DR down: the finite track is
    // within 0.06 dB/m of the infinite one (0.05 at 1 kHz, where DR is lowest).
    EXPECT_NEAR(a.col.at("decay_rate_dB_per_m")[k], b.col.at("decay_rate_dB_per_m")[k], 0.06) << k;
  }
  // Track A (docs/validation.md): high below 300 Hz, minimum at the pinned–pinned band.
  EXPECT_NEAR(b.col.at("decay_rate_dB_per_m")[4], 8.86, 0.01);   // 250 Hz
  EXPECT_NEAR(b.col.at("decay_rate_dB_per_m")[10], 0.40, 0.01);  // 1 kHz
}

// Two rails on the infinite periodic track (docs/theory.md §7.1): the
// example's rail points, without its sleeper point (the infinite track has the
// rail only). Below 300 Hz the waves decay over a few bays, so the 80-bay
// finite track far from its ends is the infinite one to round-off; near the
// pinned–pinned band its end reflections differ (standing waves).
TEST(Receptance, InfiniteTrackOnTwoRails) {
  const fs::path dir = scratch();
  std::string text = read_text(std::string(RAILDYN_SOURCE_DIR) + "/examples/two_rail_concrete_sleeper.toml");
  const std::string all = "response = [\"seat_left\", \"midspan_left\", \"seat_right\", \"sleeper_left\"]";
  ASSERT_NE(text.find(all), std::string::npos);
  text.replace(text.find(all), all.size(), "response = [\"seat_left\", \"midspan_left\", \"seat_right\"]");
  const std::size_t sleeper = text.find("[[receptance.point]]\nname = \"sleeper_left\"");
  ASSERT_NE(sleeper, std::string::npos);
  text.resize(sleeper);
  write_text(dir / "two.toml", text);
  const json fin = run_ok((dir / "two.toml").string(), dir, "finite");
  const json inf = run_ok((dir / "two.toml").string(), dir, "infinite", {"--set", "receptance.rail=\"infinite\""});
  ASSERT_FALSE(inf.is_null());
  const Csv a = read_csv(dir / "finite" / "receptance.csv"), b = read_csv(dir / "infinite" / "receptance.csv");
  ASSERT_EQ(a.rows, b.rows);
  int compared = 0;
  for (const char* col : {"seat_left_re_m_per_N", "seat_left_to_seat_right_re_m_per_N", "midspan_left_im_m_per_N",
                          "midspan_left_to_seat_right_re_m_per_N"})
    for (std::size_t k = 0; k < a.rows; ++k) {
      if (a.col.at("f_Hz")[k] > 300) break;
      const double scale =
          std::abs(b.col.at("seat_left_re_m_per_N")[k]) + std::abs(b.col.at("seat_left_im_m_per_N")[k]);
      EXPECT_NEAR(a.col.at(col)[k], b.col.at(col)[k], 1e-6 * scale) << col << " at " << a.col.at("f_Hz")[k] << " Hz";
      ++compared;
    }
  EXPECT_GT(compared, 200);
  // The finite two-rail track's peaks are classified against the infinite one; the infinite track's are not.
  EXPECT_TRUE(fin["conventions"].contains("peak_kind"));
  EXPECT_FALSE(inf["conventions"].contains("peak_kind"));
  // The decay rate on the infinite track is one-rail: refused, naming the key.
  const Result r = raildyn(
      {"receptance", (dir / "two.toml").string(), "-o", (dir / "bad").string(), "--set", "receptance.decay_rate=true",
       "--set", "receptance.decay_track=\"infinite\"", "--set", "receptance.rail=\"infinite\""},
      dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--set receptance.decay_track"), std::string::npos) << r.err;  // where the value came from
  EXPECT_NE(r.err.find("two rails"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "bad"));
}

// Two rails (issue 17): the decay rate of each rail, force and responses on it.
TEST(Receptance, DecayRateOnTwoRailsHasAColumnPerRail) {
  const fs::path dir = scratch();
  const std::string two = std::string(RAILDYN_SOURCE_DIR) + "/examples/two_rail_concrete_sleeper.toml";
  const std::vector<std::string> sets{
      "--set", "receptance.decay_rate=true",        "--set", "receptance.decay_per_band=2",
      "--set", "receptance.decay_f_min=\"200 Hz\"", "--set", "receptance.decay_f_max=\"1 kHz\""};
  const json s = run_ok(two, dir, "two", sets);
  ASSERT_TRUE(s.contains("decay_rate"));
  const Csv a = read_csv(dir / "two" / "decay_rate.csv");
  EXPECT_EQ(a.header, (std::vector<std::string>{"f_centre_Hz", "f_nominal_Hz", "decay_rate_left_dB_per_m",
                                                "decay_rate_right_dB_per_m"}));
  ASSERT_EQ(a.rows, 8u);  // 200 Hz … 1 kHz
  const json& rows = s["decay_rate"]["bands"];
  ASSERT_EQ(rows.size(), a.rows);
  for (std::size_t k = 0; k < a.rows; ++k) {
    // The example's track is mirror-symmetric: both rails decay alike.
    const double l = a.col.at("decay_rate_left_dB_per_m")[k], r = a.col.at("decay_rate_right_dB_per_m")[k];
    EXPECT_GT(l, 0) << k;
    EXPECT_NEAR(r, l, 1e-9 * l) << k;
    EXPECT_DOUBLE_EQ(rows[k]["decay_rate_left_dB_per_m"].get<double>(), l);
    EXPECT_FALSE(rows[k].contains("decay_rate_dB_per_m"));
  }
  // The roving hammer hits the left rail only: refused on two rails.
  std::vector<std::string> args{"receptance", two, "-o", (dir / "bad").string()};
  args.insert(args.end(), sets.begin(), sets.end());
  for (const char* v : {"--set", "receptance.decay_track=\"roving\""}) args.emplace_back(v);
  const Result r = raildyn(args, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("decay_track"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("left rail only"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "bad"));
}

// decay_track = "roving": the EN 15461 measurement simulated in the time
// domain (one hammer test per hit position, sensor fixed) on the same finite
// track gives the frequency-domain decay rate to within Newmark's period error.
TEST(Receptance, DecayRateRovingHammerMatchesFiniteTrack) {
  const fs::path dir = scratch();
  const std::vector<std::string> common{"--set",
                                        "track.bays=56",
                                        "--set",
                                        "receptance.f_max=\"1 kHz\"",
                                        "--set",
                                        "receptance.decay_rate=true",
                                        "--set",
                                        "receptance.decay_f_min=\"200 Hz\"",
                                        "--set",
                                        "receptance.decay_f_max=\"800 Hz\"",
                                        "--set",
                                        "receptance.decay_positions=[\"0 m\", \"0.325 m\", \"0.65 m\", \"1.3 m\", "
                                        "\"2.6 m\", \"3.9 m\", \"5.2 m\", \"7.8 m\"]"};
  auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.begin(), common.begin(), common.end());
    return extra;
  };
  const json fin = run_ok(kExample, dir, "fin", with({}));
  const json rov = run_ok(kExample, dir, "rov", with({"--set", "receptance.decay_track=\"roving\""}));
  ASSERT_TRUE(rov.contains("decay_rate"));
  EXPECT_NE(rov["decay_rate"]["track"].get<std::string>().find("roving-hammer"), std::string::npos);
  EXPECT_EQ(rov["decay_rate"]["hammer"]["hits"], 8);
  // Default Δt: 40 steps per period of the top band's upper edge (891 Hz).
  EXPECT_NEAR(rov["decay_rate"]["hammer"]["time_step_s"].get<double>(), 1.0 / (40 * 891.25), 1e-7);
  const Csv a = read_csv(dir / "fin" / "decay_rate.csv"), b = read_csv(dir / "rov" / "decay_rate.csv");
  ASSERT_EQ(a.rows, 7u);  // 200 … 800 Hz
  ASSERT_EQ(b.rows, a.rows);
  for (std::size_t k = 0; k < a.rows; ++k) {
    const double da = a.col.at("decay_rate_dB_per_m")[k], db = b.col.at("decay_rate_dB_per_m")[k];
    EXPECT_NEAR(db, da, 0.01 * da) << "band " << a.col.at("f_nominal_Hz")[k] << " Hz";  // 0.5 % measured
  }
  // The hammer keys belong to the roving test only, and the step must resolve the top band.
  const Result r1 = raildyn({"receptance", kExample, "-o", (dir / "bad1").string(), "--set",
                             "receptance.decay_rate=true", "--set", "receptance.decay_hammer_duration=\"0.1 s\""},
                            dir);
  EXPECT_EQ(r1.code, 2);
  EXPECT_NE(r1.err.find("is used only with receptance.decay_track = \"roving\""), std::string::npos) << r1.err;
  const Result r2 =
      raildyn({"receptance", kExample, "-o", (dir / "bad2").string(), "--set", "receptance.decay_rate=true", "--set",
               "receptance.decay_track=\"roving\"", "--set", "receptance.decay_hammer_time_step=\"1 ms\""},
              dir);
  EXPECT_EQ(r2.code, 2);
  EXPECT_NE(r2.err.find("receptance.decay_hammer_time_step = \"1 ms\": must resolve the top band"), std::string::npos)
      << r2.err;
  EXPECT_FALSE(fs::exists(dir / "bad1"));
  EXPECT_FALSE(fs::exists(dir / "bad2"));
}

TEST(Receptance, DecayRateBadInputExitsWith2) {
  const fs::path dir = scratch();
  const std::string text = read_text(kExample);
  struct Bad {
    std::string to, message;
  };
  const std::vector<Bad> cases{
      {"count = 400\ndecay_rate = true\ndecay_at = \"midspan 60\"",
       "receptance.decay_at = \"midspan 60\": the decay positions reach 42.9 m from the excitation at x = 39 m, "
       "beyond the rail end at 65 m: use a mid-span K ≤ 33 or a longer track"},
      {"count = 400\ndecay_f_min = \"200 Hz\"",
       "receptance.decay_f_min = \"200 Hz\": is used only with receptance.decay_rate = true"},
      {"count = 400\ndecay_rate = true\ndecay_track = \"semi-infinite\"",
       "receptance.decay_track = \"semi-infinite\": unknown value"},
      {"count = 400\ndecay_rate = true\ndecay_f_max = \"4 kHz\"", "must not exceed receptance.f_max = 3000 Hz"},
      {"count = 400\ndecay_rate = true\ndecay_positions = [\"0 m\", \"2 m\", \"1 m\"]", "the distances must increase"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Bad& b = cases[i];
    SCOPED_TRACE(b.to);
    const fs::path bad = dir / ("bad" + std::to_string(i) + ".toml");
    write_text(bad, replaced(text, "count = 400", b.to));
    const fs::path out = dir / ("out" + std::to_string(i));
    const Result r = raildyn({"receptance", bad.string(), "-o", out.string()}, dir);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_TRUE(starts_with(r.err, "raildyn: error: " + bad.string() + ":")) << r.err;
    EXPECT_NE(r.err.find(b.message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
  // A track too short for the EN 15461 range (66 L = 42.9 m) says how long it must be.
  const Result r = raildyn({"receptance", kExample, "-o", (dir / "short").string(), "--set", "track.bays=60", "--set",
                            "receptance.decay_rate=true"},
                           dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("at least 43.875 m (68 bays of 0.65 m)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "short"));
}

// rail = "infinite": the FRFs of the infinite periodic track continuing the
// example's track (periodic_track.hpp), checked against the library call and
// against the finite 100-bay track, which it matches where the end
// reflections are attenuated: measured 4e-8 below 500 Hz, 2e-3 at 500-900 Hz
// (the largest differences, 20-30 %, are at the two pinned-pinned
// frequencies near 945 and 2676 Hz, where the waves decay least).
TEST(ReceptanceCli, InfiniteRailMatchesTheLibraryAndTheLongFiniteTrack) {
  const fs::path dir = scratch();
  const json inf = run_ok(kExample, dir, "inf", {"--set", "receptance.rail=\"infinite\""});
  EXPECT_NE(inf["track"]["model"].get<std::string>().find("infinite"), std::string::npos);
  run_ok(kExample, dir, "fin");
  const Csv a = read_csv(dir / "inf" / "receptance.csv"), b = read_csv(dir / "fin" / "receptance.csv");
  ASSERT_EQ(a.rows, b.rows);
  const std::vector<double>& f = a.col.at("f_Hz");
  const raildyn::LoadedTrackCase c = raildyn::load_track_case(kExample);
  const double x_mid = 32.5;  // mid-span 50
  const std::vector<std::complex<double>> lib = raildyn::infinite_track_receptance(c.track, x_mid, x_mid, f);
  for (std::size_t k = 0; k < a.rows; ++k) {
    const std::complex<double> ai(a.col.at("midspan_re_m_per_N")[k], a.col.at("midspan_im_m_per_N")[k]);
    const std::complex<double> bi(b.col.at("midspan_re_m_per_N")[k], b.col.at("midspan_im_m_per_N")[k]);
    EXPECT_LT(std::abs(ai - lib[k]), 1e-12 * std::abs(lib[k])) << f[k];
    const double tol = f[k] < 500 ? 1e-6 : f[k] < 900 ? 5e-3 : HUGE_VAL;
    EXPECT_LT(std::abs(ai - bi), tol * std::abs(ai)) << f[k];
  }
  // 0 Hz is not available on the infinite track.
  const Result r =
      raildyn({"receptance", kExample, "-o", (dir / "zero").string(), "--set", "receptance.rail=\"infinite\"", "--set",
               "receptance.spacing=\"linear\"", "--set", "receptance.f_min=0"},
              dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("receptance.rail"), std::string::npos) << r.err;
}

}  // namespace

namespace {

// track.ends = "nonreflecting" (docs/input.md §4.2.9): 4 bays of the example's
// track with non-reflecting ends give the infinite track's FRFs (every
// column, direct and transfer, 10 Hz – 3 kHz) to round-off; the summary
// names the ends; `modes` and `run` with generalized-α refuse them (exit 2,
// the key named).
TEST(ReceptanceCli, NonreflectingEndsOnFourBaysAreTheInfiniteTrack) {
  const fs::path dir = scratch();
  const std::vector<std::string> sets{"--set", "track.bays=4",
                                      "--set", "track.ends=\"nonreflecting\"",
                                      "--set", "receptance.point.0.at=\"sleeper 2\"",
                                      "--set", "receptance.point.1.at=\"midspan 2\""};
  const json fin = run_ok(kExample, dir, "fin", sets);
  std::vector<std::string> inf_sets = sets;
  inf_sets.insert(inf_sets.end(), {"--set", "receptance.rail=\"infinite\""});
  run_ok(kExample, dir, "inf", inf_sets);
  ASSERT_FALSE(fin.is_null());
  EXPECT_EQ(fin["track"]["left_end"], "nonreflecting");
  EXPECT_NE(fin["track"]["model"].get<std::string>().find("non-reflecting"), std::string::npos);
  const Csv a = read_csv(dir / "fin" / "receptance.csv"), b = read_csv(dir / "inf" / "receptance.csv");
  ASSERT_EQ(a.rows, b.rows);
  ASSERT_EQ(a.header, b.header);
  for (const std::string& name : a.header) {
    if (name == "f_Hz") continue;
    double scale = 0;
    for (double v : b.col.at(name)) scale = std::max(scale, std::abs(v));
    for (std::size_t k = 0; k < a.rows; ++k)
      EXPECT_LT(std::abs(a.col.at(name)[k] - b.col.at(name)[k]), 1e-9 * scale) << name << " " << a.col.at("f_Hz")[k];
  }
  for (const char* command : {"run", "modes"}) {
    const fs::path c = dir / (std::string(command) + ".toml");
    write_text(c, replaced(read_text(kFlagship), "ends = \"clamped\"", "ends = \"nonreflecting\""));
    std::vector<std::string> args{command, c.string(), "-o", (dir / command).string()};
    const bool modes = std::string(command) == "modes";
    if (modes)
      args.insert(args.end(), {"--count", "4"});
    else  // run takes them with Newmark's average acceleration on a fixed track only
      args.insert(args.end(), {"--set", "solver.scheme=\"generalized_alpha\""});
    const Result r = raildyn(args, dir);
    EXPECT_EQ(r.code, 2) << command << ": " << r.err;
    EXPECT_NE(r.err.find(modes ? "track.ends = \"nonreflecting\": the non-reflecting rail ends exist in the frequency "
                                 "domain (raildyn receptance"
                               : "track.ends = \"nonreflecting\": not with solver.scheme = \"generalized_alpha\""),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find(c.filename().string() + ":"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / command));
  }
}

// Two rails (docs/theory.md §7.4): 4 bays of the concrete beam-sleeper
// example with non-reflecting ends are the infinite periodic two-rail track,
// every column (direct, same-rail and cross-rail transfer) to 1e-9 of its
// scale (measured 1.8e-13).
TEST(ReceptanceCli, NonreflectingEndsOnTwoRailsAreTheInfiniteTrack) {
  const fs::path dir = scratch();
  const std::string example = std::string(RAILDYN_SOURCE_DIR) + "/examples/two_rail_concrete_sleeper.toml";
  const std::vector<std::string> sets{"--set", "track.bays=4",
                                      "--set", "track.ends=\"nonreflecting\"",
                                      "--set", "receptance.count=60",
                                      "--set", "receptance.point.0.at=\"sleeper 2\"",
                                      "--set", "receptance.point.1.at=\"midspan 2\"",
                                      "--set", "receptance.point.2.at=\"sleeper 2\"",
                                      "--set", "receptance.point.3.at=\"midspan 2\"",
                                      "--set", "receptance.point.3.on=\"rail\""};
  const json fin = run_ok(example, dir, "fin", sets);
  std::vector<std::string> inf_sets = sets;
  inf_sets.insert(inf_sets.end(), {"--set", "receptance.rail=\"infinite\""});
  run_ok(example, dir, "inf", inf_sets);
  ASSERT_FALSE(fin.is_null());
  EXPECT_EQ(fin["track"]["left_end"], "nonreflecting");
  const Csv a = read_csv(dir / "fin" / "receptance.csv"), b = read_csv(dir / "inf" / "receptance.csv");
  ASSERT_EQ(a.rows, b.rows);
  ASSERT_EQ(a.header, b.header);
  for (const std::string& name : a.header) {
    // (Phases through re and im: the cross-rail phase lies near ±π, where round-off may wrap it.)
    if (name == "f_Hz" || name.find("_phase_") != std::string::npos) continue;
    double scale = 0;
    for (double v : b.col.at(name)) scale = std::max(scale, std::abs(v));
    for (std::size_t k = 0; k < a.rows; ++k)
      EXPECT_LT(std::abs(a.col.at(name)[k] - b.col.at(name)[k]), 1e-9 * scale) << name << " " << a.col.at("f_Hz")[k];
  }
}

}  // namespace
