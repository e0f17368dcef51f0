// Tests of what the figures of `raildyn plot` show (issue 22 §1, docs/input.md
// §12.1): the headline sensitivity study as a readable grid (no text overlaps,
// words instead of TOML keys, under-resolved cases marked, impact-factor bars
// from 1); the PSD of a run up to 1/(10 dt); the contact force against x with
// the sleepers; identical curves said so; --format png,pdf keeping both; a
// time window and an overlaid folder; bad windows exit 2. Every figure's
// layout (plot.py check_layout: matplotlib's extent of every text) is clean.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../support/cli.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using raildyn::testing::read_text;
using raildyn::testing::Result;
using raildyn::testing::write_text;

const std::string kExamples = std::string(RAILDYN_SOURCE_DIR) + "/examples/";

Result raildyn(const std::vector<std::string>& args, const fs::path& dir) {
  return raildyn::testing::run_cli(args, dir);
}

/// `raildyn plot` with `extra` arguments; index.json, after checking that nothing was
/// printed on stderr, no warning recorded and every figure's layout is clean.
json plot(const fs::path& out, const fs::path& dir, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"plot", out.string(), "--dpi", "60", "-q"};
  args.insert(args.end(), extra.begin(), extra.end());
  const Result r = raildyn(args, dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const json index = json::parse(read_text(out / "figures/index.json"));
  EXPECT_TRUE(index["warnings"].empty()) << index["warnings"].dump();
  for (const json& f : index["figures"]) {
    EXPECT_TRUE(f["layout"]["overlaps"].empty()) << f["file"] << ": " << f["layout"]["overlaps"].dump();
    EXPECT_TRUE(f["layout"]["outside"].empty()) << f["file"] << ": " << f["layout"]["outside"].dump();
  }
  return index;
}

json figure(const json& index, const std::string& file) {
  for (const json& f : index["figures"])
    if (f["file"] == file) return f;
  ADD_FAILURE() << file << " not in index.json";
  return json::object();
}

/// Column `name` of a CSV file.
std::vector<double> csv_column(const fs::path& file, const std::string& name) {
  std::istringstream in(read_text(file));
  std::string line;
  std::getline(in, line);
  std::stringstream hs(line);
  int at = -1, j = 0;
  for (std::string c; std::getline(hs, c, ','); ++j)
    if (c == name) at = j;
  EXPECT_GE(at, 0) << file << ": no column " << name;
  std::vector<double> v;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string c;
    for (int k = 0; k <= at && std::getline(ls, c, ','); ++k) {
    }
    v.push_back(std::stod(c));
  }
  return v;
}

fs::path short_run(const fs::path& dir, const std::string& name, const std::string& speed) {
  const fs::path out = dir / name;
  const Result r = raildyn(
      {"run", kExamples + "seed001_singular_defect.toml", "-o", out.string(), "-q", "--set",
       "vehicle.position=\"45.2 m\"", "--set", "solver.distance=\"0.5 m\"", "--set", "postprocess.skip=\"0.1 m\"",
       "--set", "postprocess.psd=true", "--set", "vehicle.speed=\"" + speed + "\""},
      dir);
  EXPECT_EQ(r.code, 0) << r.err;
  return out;
}

// The README's headline study (10 one-at-a-time variations, seed 001 §4), shortened:
// 10 panels in a grid of 4 columns with one legend, no text overlapping, axes named in
// words ("pad stiffness", not track.pad.stiffness) and impact-factor bars from 1.
TEST(PlotFigures, TenVariationStudyIsAReadableGrid) {
  const fs::path dir = raildyn::testing::scratch("plotfig_");
  const fs::path study = dir / "study.toml";
  std::string text = "[study]\nbase = \"" + kExamples +
                     "seed001_singular_defect.toml\"\nwrite_timeseries = false\n"
                     "[study.set]\nvehicle.position = \"45.2 m\"\nsolver.distance = \"0.4 m\"\n"
                     "postprocess.skip = \"0.1 m\"\n";
  const std::vector<std::string> keys = {
      "track.pad.stiffness",         "track.pad.damping",        "track.ballast.stiffness",   "track.ballast.damping",
      "track.subgrade.stiffness",    "track.subgrade.damping",   "vehicle.primary.stiffness", "vehicle.primary.damping",
      "vehicle.secondary.stiffness", "vehicle.secondary.damping"};
  for (const auto& k : keys) text += "[[study.scale]]\nkey = \"" + k + "\"\nfactors = [\"1/3\", 3]\n";
  write_text(study, text);
  const fs::path out = dir / "study";
  const Result r = raildyn({"study", study.string(), "-o", out.string(), "-q", "--threads", "2"}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const json index = plot(out, dir);
  const json sf = figure(index, "study_pmax.png");
  EXPECT_EQ(sf["values"]["cases_ok"].get<int>(), 21);
  for (const auto& k : keys) {
    EXPECT_EQ(sf["values"][k + "_points"].get<int>(), 3) << k;
    const std::string axis = sf["values"][k + "_axis"];
    EXPECT_EQ(axis.find(k), std::string::npos) << axis;  // words, not the TOML key
    EXPECT_NE(axis.find("factor"), std::string::npos) << axis;
  }
  EXPECT_EQ(sf["values"]["track.pad.stiffness_axis"], "pad stiffness: factor [–]");
  const json bars = figure(index, "study_impact_factor.png");
  EXPECT_EQ(bars["values"]["x_from"].get<double>(), 1.0);
  EXPECT_EQ(bars["values"]["cases"].get<int>(), 21);
}

// Cases whose time step does not resolve the defect (a warning in study.json) are counted
// and drawn open; the speed axis is in km/h and named in words.
TEST(PlotFigures, UnderResolvedStudyPointsAreMarked) {
  const fs::path dir = raildyn::testing::scratch("plotfig_");
  const fs::path study = dir / "study.toml";
  write_text(study, "[study]\nbase = \"" + kExamples +
                        "seed001_singular_defect.toml\"\nwrite_timeseries = false\n"
                        "[study.set]\nvehicle.position = \"45.2 m\"\nsolver.distance = \"0.4 m\"\n"
                        "postprocess.skip = \"0.1 m\"\n"
                        "[[study.sweep]]\nkey = \"vehicle.speed\"\nvalues = [\"50 km/h\", \"200 km/h\"]\n");
  const fs::path out = dir / "study";
  ASSERT_EQ(raildyn({"study", study.string(), "-o", out.string(), "-q", "--threads", "2"}, dir).code, 0);
  const json doc = json::parse(read_text(out / "study.json"));
  int warned = 0;
  for (const json& c : doc["cases"])
    for (const json& w : c.value("warnings", json::array()))
      if (w.get<std::string>().find("time_step") != std::string::npos) ++warned;
  ASSERT_EQ(warned, 1);  // 200 km/h crosses the 40 mm dip in 7.2 steps of 0.1 ms
  const json sf = figure(plot(out, dir), "study_pmax.png");
  EXPECT_EQ(sf["values"]["cases_under_resolved"].get<int>(), warned);
  EXPECT_EQ(sf["values"]["vehicle.speed_axis"], "speed [km/h]");
}

// The PSD of a run is drawn up to a tenth of the sample rate (periods of >= 10 steps), not
// to Nyquist; the contact force against x marks every sleeper the wheel passes; both
// formats are kept with --format png,pdf.
TEST(PlotFigures, RunPsdSleepersAndBothFormats) {
  const fs::path dir = raildyn::testing::scratch("plotfig_");
  const fs::path out = short_run(dir, "run", "100 km/h");
  const json index = plot(out, dir, {"--format", "png,pdf"});
  const json summary = json::parse(read_text(out / "summary.json"));
  const double dt = summary["dt_s"];
  const json psd = figure(index, "psd.png");
  EXPECT_NEAR(psd["values"]["f_shown_max_Hz"].get<double>(), 0.1 / dt, 1e-9 / dt);
  EXPECT_NEAR(psd["values"]["f_nyquist_Hz"].get<double>(), 0.5 / dt, 1e-9 / dt);
  for (const json& f : index["figures"]) {
    const std::string png = f["file"];
    ASSERT_EQ(f["files"].size(), 2u) << png;
    for (const json& file : f["files"]) EXPECT_TRUE(fs::is_regular_file(out / "figures" / file.get<std::string>()));
  }
  // Sleepers at (i + 1/2) spacing; the count shown is the number inside each wheel's x range.
  const json cx = figure(index, "contact_force_x.png");
  const double spacing = summary["input"]["track"]["spacing"];
  const int bays = summary["input"]["track"]["bays"];
  int shown = 0;
  for (const auto& [w, s] : summary["wheels"].items()) {
    const auto x = csv_column(out / "timeseries.csv", "x_" + w + "_m");
    const double lo = *std::min_element(x.begin(), x.end()), hi = *std::max_element(x.begin(), x.end());
    int n = 0;
    for (int i = 0; i < bays; ++i) n += (i + 0.5) * spacing >= lo && (i + 0.5) * spacing <= hi;
    shown += n;
    EXPECT_EQ(cx["values"][w + "_sleepers_shown"].get<int>(), n) << w;
    EXPECT_EQ(cx["values"][w + "_x_from_m"].get<double>(), lo);
  }
  EXPECT_GT(shown, 0);
  EXPECT_EQ(cx["values"]["w1_defects_shown"].get<int>(), 1);  // the 40 mm dip under w1
}

// Two rails with a dip on the left rail only: contact_force_x marks the dip under the
// left wheel and not under the right one (examples/two_rail_dip_left.toml, shortened).
TEST(PlotFigures, DipOnOneRailIsMarkedOnlyUnderThatRailsWheel) {
  const fs::path dir = raildyn::testing::scratch("plotfig_");
  const fs::path out = dir / "two_rail";
  const Result r = raildyn({"run", kExamples + "two_rail_dip_left.toml", "-o", out.string(), "-q", "--set",
                            "vehicle.position=\"22.9 m\"", "--set", "solver.distance=\"1 m\""},
                           dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const json cx = figure(plot(out, dir), "contact_force_x.png");
  EXPECT_EQ(cx["values"]["w1_left_defects_shown"].get<int>(), 1);
  EXPECT_FALSE(cx["values"].contains("w1_right_defects_shown")) << cx["values"].dump();
  EXPECT_GT(cx["values"]["w1_right_sleepers_shown"].get<int>(), 0);
}

// A time window and a second run overlaid: P_max is that of the window (the CSV's rows
// inside it) and the overlay names the columns it drew.
TEST(PlotFigures, WindowAndOverlay) {
  const fs::path dir = raildyn::testing::scratch("plotfig_");
  const fs::path a = short_run(dir, "a", "100 km/h"), b = short_run(dir, "b", "120 km/h");
  const json index = plot(a, dir, {b.string(), "--from", "0.01 s", "--to", "0.03 s"});
  EXPECT_EQ(index["window"]["axis"], "t");
  EXPECT_EQ(index["overlays"].size(), 1u);
  const json cf = figure(index, "contact_force.png");
  const auto t = csv_column(a / "timeseries.csv", "t_s"), F = csv_column(a / "timeseries.csv", "F_w1_N");
  double pmax = -1e300;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= 0.01 && t[i] <= 0.03) pmax = std::max(pmax, F[i]);
  EXPECT_EQ(cf["values"]["w1_P_max_N"].get<double>(), pmax);
  const auto overlaid = cf["values"]["overlaid"].get<std::vector<std::string>>();
  EXPECT_EQ(overlaid.size(), 4u);
  EXPECT_EQ(overlaid[0], b.string() + ":F_w1_N");

  // A measured CSV (raildyn's column names) overlaid the same way: its rows in the window.
  write_text(dir / "measured.csv", "t_s,F_w1_N\n0.005,100000\n0.015,150000\n0.025,110000\n");
  const json measured = plot(a, dir, {(dir / "measured.csv").string()});
  EXPECT_EQ(measured["overlays"][0]["kind"], "csv");
  EXPECT_EQ(figure(measured, "contact_force.png")["values"]["overlaid"],
            json::array({(dir / "measured.csv").string() + ":F_w1_N"}));

  // Bad windows and overlays: exit 2 with a message, nothing replaced.
  Result r = raildyn({"plot", a.string(), "--from", "0.03 s", "--to", "0.01 s"}, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("the window is empty"), std::string::npos) << r.err;
  r = raildyn({"plot", a.string(), "--from", "0.01 s", "--to", "40 m"}, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("both as times (s) or both as positions (m)"), std::string::npos) << r.err;
  r = raildyn({"plot", a.string(), "--from", "soon"}, dir);
  EXPECT_EQ(r.code, 2);
  r = raildyn({"plot", a.string(), (dir / "nothing").string()}, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no such folder or CSV file to overlay"), std::string::npos) << r.err;
  r = raildyn({"plot", a.string(), "--format", "png,svg"}, dir);
  EXPECT_EQ(r.code, 2);
}

// Reciprocity makes the two transfer receptances identical: the second is dashed and its
// legend says "identical to"; the finite track's peaks above 1.1 f_pp are counted apart.
TEST(PlotFigures, IdenticalReceptancesSaySo) {
  const fs::path dir = raildyn::testing::scratch("plotfig_");
  const fs::path out = dir / "rec";
  const Result r = raildyn({"receptance", kExamples + "seed002_track_receptance.toml", "-o", out.string(), "-q",
                            "--threads", "1", "--set", "receptance.count=80"},
                           dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const json index = plot(out, dir);
  const json rf = figure(index, "receptance.png");
  EXPECT_EQ(rf["values"]["identical"]["midspan_to_sleeper"], "sleeper_to_midspan");
  const json summary = json::parse(read_text(out / "summary.json"));
  const json track = summary["input"]["track"];
  const double f_pp =
      std::pow(M_PI / track["spacing"].get<double>(), 2) *
      std::sqrt(track["rail"]["bending_stiffness"].get<double>() / track["rail"]["mass_per_length"].get<double>()) /
      (2 * M_PI);
  int above = 0, total = 0;
  for (const json& frf : summary["frfs"])
    for (const json& p : frf["peaks"]["receptance"]) {
      ++total;
      above += p["f_Hz"].get<double>() > 1.1 * f_pp;
    }
  EXPECT_EQ(rf["values"]["peaks_above_pinned_pinned"].get<int>(), above);
  EXPECT_EQ(rf["values"]["peaks_resonance"].get<int>(), total - above);
}

}  // namespace
