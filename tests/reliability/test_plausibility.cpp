// Plausibility of a case (issue 21 §2, simulation/plausibility.hpp,
// docs/errors.md): the closed forms (static deflection, critical speed), the
// unit slips of the issue each warned with the value and the slip, too few
// steps or a step longer than the run refused, a bare speed noted, an
// unreachable defect and an over-fine mesh named, no example affected, and the
// resource estimate's wall time within 2x.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "raildyn/core/error.hpp"
#include "raildyn/io/case_reader.hpp"
#include "raildyn/io/study_reader.hpp"
#include "raildyn/simulation/plausibility.hpp"
#include "raildyn/simulation/resources.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kFlagship = std::string(RAILDYN_SOURCE_DIR) + "/examples/flagship_diff_dip.toml";

raildyn::CaseSpec flagship(const std::vector<std::string>& sets = {}) {
  return raildyn::load_case(kFlagship, sets).spec;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

/// The one warning (or note) of `list` containing `part`; fails if none.
std::string find(const std::vector<std::string>& list, const std::string& part) {
  for (const auto& s : list)
    if (contains(s, part)) return s;
  ADD_FAILURE() << "no message containing '" << part << "' among " << list.size();
  return "";
}

/// Message of the InputError thrown by loading the flagship with `sets`.
std::string load_error(const std::vector<std::string>& sets) {
  try {
    flagship(sets);
  } catch (const raildyn::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

// --- Closed forms ------------------------------------------------------------

TEST(Plausibility, StaticDeflectionAndCriticalSpeedFollowTheWinklerBeam) {
  const raildyn::CaseSpec c = flagship();
  // Seat: 120 and 100 MN/m in series = 54.55 MN/m over 0.65 m.
  const double kf = (1 / (1 / 120e6 + 1 / 100e6)) / 0.65;
  EXPECT_NEAR(raildyn::support_stiffness_per_length(c.track), kf, 1e-9 * kf);
  const double beta = std::pow(kf / (4 * 6.4e6), 0.25);
  EXPECT_NEAR(raildyn::static_rail_deflection(c.track, 66.2e3), 66.2e3 * beta / (2 * kf), 1e-15);
  EXPECT_NEAR(raildyn::static_rail_deflection(c.track, 66.2e3), 0.53e-3, 0.01e-3);  // docs/theory.md §11
  const double m = 60 + 125 / 0.65;
  EXPECT_NEAR(raildyn::critical_speed(c.track), std::pow(4 * 6.4e6 * kf / (m * m), 0.25), 1e-9);
  EXPECT_NEAR(raildyn::critical_speed(c.track), 429, 1);  // docs/theory.md §11
  // Doubling EI: w0 ∝ EI^(-1/4), v_cr ∝ EI^(1/4).
  raildyn::TrackSpec stiff = c.track;
  stiff.section.bending_stiffness *= 16;
  EXPECT_NEAR(raildyn::static_rail_deflection(stiff, 66.2e3), raildyn::static_rail_deflection(c.track, 66.2e3) / 2,
              1e-12);
  EXPECT_NEAR(raildyn::critical_speed(stiff), 2 * raildyn::critical_speed(c.track), 1e-9);
}

// --- Steps (errors) ------------------------------------------------------------

TEST(Plausibility, StepLongerThanTheRunIsAnInputError) {
  const std::string e = load_error({"solver.time_step=\"1 s\""});
  EXPECT_EQ(e,
            "--set solver.time_step: solver.time_step = 1 s is longer than the whole run (0.18 s, 5 m at 100 "
            "km/h): the wheels would travel 27.78 m in one step; a time step of 1e-5 to 1e-4 s is usual (was \"1 "
            "ms\" or \"1 µs\" meant?)");
}

TEST(Plausibility, FewerThanTheMinimumStepsIsAnInputError) {
  const std::string e = load_error({"solver.time_step=\"0.01 s\""});
  EXPECT_EQ(e,
            "--set solver.time_step: solver.time_step = 0.01 s gives only 18 steps over the run (0.18 s); at least "
            "30 are needed for a time-domain result: use solver.time_step <= 0.006 s (1e-5 to 1e-4 s is usual) or "
            "a longer run");
  EXPECT_NO_THROW(flagship({"solver.time_step=\"0.006 s\""}));  // exactly 30 steps
}

TEST(Plausibility, ARunLongerThanAskedSaysByHowMuch) {
  // 0.18 s / 0.0029 s = 62.07: 63 steps, 1.5 % longer.
  const raildyn::CaseSpec c = flagship({"solver.time_step=\"0.0029 s\""});
  const std::string n = find(c.notes, "the run lasts");
  EXPECT_EQ(n,
            "the run lasts 63 steps of 0.0029 s = 0.1827 s, 0.0027 s more than the 0.18 s asked for (a whole "
            "number of steps): the wheels travel 5.075 m, 75 mm more than 5 m");
  EXPECT_TRUE(flagship().notes.empty());  // 5 m = 9000 steps exactly: nothing
  // Less than 0.5 % longer (the examples): nothing.
  for (const auto& note : flagship({"solver.distance=\"5.0001 m\""}).notes)
    EXPECT_FALSE(contains(note, "the run lasts")) << note;
}

// --- Unit slips (warnings) ---------------------------------------------------------

TEST(Plausibility, WheelLoadInMegaNewtonWarnsWithTheSlip) {
  const raildyn::CaseSpec c = flagship({"vehicle.wheel.static_load=\"66.2 MN\""});
  const std::string w = find(c.warnings, "vehicle.wheel.static_load = 6.62e+04 kN");
  EXPECT_TRUE(contains(w,
                       "outside the plausible 1–500 kN of a static wheel load; a factor 1000 too large — a unit "
                       "slip by 1 SI prefix (e.g. \"MN\" for \"kN\")?"))
      << w;
  const std::string d = find(c.warnings, "the static rail deflection under wheel 'w1' would be about 531 mm");
  EXPECT_TRUE(contains(d, "outside the plausible 0.01–10 mm of a railway track")) << d;
  const raildyn::CaseSpec huge = flagship({"vehicle.wheel.static_load=1e12"});
  find(huge.warnings, "static wheel load; a factor 1e+09 too large");
  find(huge.warnings, "the static rail deflection under wheel 'w1' would be about 8.02e+06 mm");  // 8 km
}

TEST(Plausibility, SupportStiffnessAndMassSlipsWarn) {
  {
    const raildyn::CaseSpec c = flagship({"track.pad.stiffness=\"120 kN/m\""});
    const std::string w = find(c.warnings, "track.pad.stiffness = 0.12 MN/m");
    EXPECT_TRUE(contains(w, "a factor 1000 too small")) << w;
    find(c.warnings, "the static rail deflection under wheel 'w1' would be about 5");  // ≈ 52 mm
  }
  find(flagship({"track.ballast.stiffness=1e-30"}).warnings, "track.ballast.stiffness = 1e-36 MN/m");
  find(flagship({"track.rail.bending_stiffness=1e30"}).warnings, "track.rail.bending_stiffness = 1e+24 MN m^2");
  find(flagship({"track.rail.bending_stiffness=1e30"}).warnings, "mm (beam on elastic foundation");
  const std::string s = find(flagship({"track.sleeper.mass=\"1e-30 kg\""}).warnings, "track.sleeper.mass = 1e-30 kg");
  EXPECT_TRUE(contains(s, "outside the plausible 10–2000 kg of a sleeper mass (per rail seat)")) << s;
  // The file's line where the value stands (not an override).
  const std::string text = [] {
    std::ifstream in(kFlagship);
    std::stringstream b;
    b << in.rdbuf();
    return b.str();
  }();
  const std::string edited = text.substr(0, text.find("mass = \"125 kg\"")) + "mass = \"125 g\"" +
                             text.substr(text.find("mass = \"125 kg\"") + std::string("mass = \"125 kg\"").size());
  const raildyn::CaseSpec f = raildyn::load_case_text(edited, "case.toml", {}).spec;
  const std::string l = find(f.warnings, "track.sleeper.mass");
  EXPECT_TRUE(l.rfind("case.toml:24: track.sleeper.mass = 0.125 kg", 0) == 0) << l;
  EXPECT_TRUE(contains(l, "a factor 1000 too small")) << l;
}

// --- Speed ---------------------------------------------------------------------------

TEST(Plausibility, BareSpeedGetsANoteInKilometresPerHour) {
  const raildyn::CaseSpec c = flagship({"vehicle.speed=100"});
  EXPECT_EQ(find(c.notes, "vehicle.speed"),
            "--set vehicle.speed: vehicle.speed = 100 has no unit and is read in m/s: 100 m/s = 360 km/h; write \"100 "
            "km/h\" if that was meant");
  for (const auto& n : flagship().notes) EXPECT_FALSE(contains(n, "vehicle.speed")) << n;
}

TEST(Plausibility, SpeedNearTheCriticalWarnsAndAboveIsRefused) {
  const raildyn::CaseSpec near = flagship({"vehicle.speed=\"1300 km/h\"", "solver.distance=\"1 m\""});
  const std::string w = find(near.warnings, "of the critical speed 1543 km/h");
  EXPECT_TRUE(contains(w, "vehicle.speed = 1300 km/h is 84 % of the critical speed")) << w;
  EXPECT_NO_THROW(raildyn::check_critical_speed(near, "case.toml"));
  const raildyn::CaseSpec fast = flagship({"vehicle.speed=\"1e6 km/h\"", "solver.distance=\"30 m\"",
                                           "vehicle.position=\"5 m\"", "solver.time_step=\"1e-8 s\""});
  try {
    raildyn::check_resources(fast, "case.toml");
    ADD_FAILURE() << "not refused";
  } catch (const raildyn::InputError& e) {
    EXPECT_TRUE(contains(e.what(),
                         "case.toml: vehicle.speed = 1e+06 km/h is above the critical speed 1543 km/h of "
                         "this track"))
        << e.what();
    EXPECT_TRUE(contains(e.what(), "or pass --allow-large to run it anyway")) << e.what();
  }
}

// --- Defects never reached, mesh ---------------------------------------------------------

TEST(Plausibility, DefectBehindTheWheelOrBeyondTheRunWarnsNamingIt) {
  const std::string behind =
      find(flagship({"irregularity.0.start=\"10 m\""}).warnings, "irregularity.0 (cosine_dip, x = 10 … 10.04 m)");
  EXPECT_TRUE(contains(behind, "is never reached: the wheels run over x = 27 … 32 m only (it lies behind the wheels)"))
      << behind;
  const std::string beyond = find(flagship({"irregularity.0.start=\"40 m\""}).warnings, "irregularity.0");
  EXPECT_TRUE(contains(beyond, "(it lies beyond the end of the run)")) << beyond;
  for (const auto& w : flagship().warnings) EXPECT_FALSE(contains(w, "never reached")) << w;
}

TEST(Plausibility, ElementsShorterThanTheRailHeightGetANote) {
  const raildyn::CaseSpec c = flagship({"track.elements_per_bay=1000", "solver.distance=\"0.1 m\""});
  const std::string n = find(c.notes, "track.elements_per_bay = 1000: rail elements of 0.65 mm");
  EXPECT_TRUE(contains(n, "beam theory does not describe the rail on that scale")) << n;
  EXPECT_TRUE(flagship({"track.elements_per_bay=12"}).notes.empty());
}

// --- Examples: nothing new -----------------------------------------------------------------

TEST(Plausibility, NoExampleTriggersAnyCheck) {
  int checked = 0;
  for (const auto& e : fs::directory_iterator(fs::path(RAILDYN_SOURCE_DIR) / "examples")) {
    if (e.path().extension() != ".toml") continue;
    std::ifstream in(e.path());
    std::stringstream b;
    b << in.rdbuf();
    const std::string text = b.str();
    std::vector<raildyn::CaseSpec> specs;
    if (contains(text, "\n[study]")) {
      const raildyn::StudySpec s = raildyn::load_study(e.path().string());
      for (const auto& c : s.cases) specs.push_back(c.loaded.spec);
    } else if (contains(text, "\n[vehicle]")) {
      specs.push_back(raildyn::load_case(e.path().string()).spec);
    }
    for (const raildyn::CaseSpec& c : specs) {
      const raildyn::Plausibility p = raildyn::check_plausibility(c);
      EXPECT_TRUE(p.errors.empty() && p.warnings.empty() && p.notes.empty())
          << e.path() << ": " << (p.errors.empty() ? "" : p.errors[0]) << (p.warnings.empty() ? "" : p.warnings[0])
          << (p.notes.empty() ? "" : p.notes[0]);
      EXPECT_NO_THROW(raildyn::check_critical_speed(c, e.path().string()));
      ++checked;
    }
  }
  EXPECT_GT(checked, 20);
}

// --- Resource estimate: wall time within 2x -----------------------------------------------

TEST(Plausibility, WallTimeEstimateIsWithinTwiceTheMeasuredRuns) {
  // Measured on an idle machine (README; issue 21 §2): the flagship, 1.3e3 DOFs,
  // 12.6 ns per DOF and step; the flagship with elements_per_bay = 1000,
  // 2.0e5 DOFs and 9000 steps, 79 s.
  const raildyn::ResourceEstimate small = raildyn::estimate_resources(flagship());
  const double per_small = small.wall_s / (small.steps * small.dofs);
  EXPECT_GT(per_small, 12.6e-9 / 2);
  EXPECT_LT(per_small, 12.6e-9 * 2);
  const raildyn::ResourceEstimate fine = raildyn::estimate_resources(flagship({"track.elements_per_bay=1000"}));
  EXPECT_EQ(fine.steps, 9000);
  EXPECT_NEAR(fine.dofs, 2.0e5, 0.01e5);
  EXPECT_GT(fine.wall_s, 79.0 / 2);
  EXPECT_LT(fine.wall_s, 79.0 * 2);
  // Linear in the steps; per DOF and step monotone in the DOFs.
  const raildyn::ResourceEstimate twice = raildyn::estimate_resources(flagship({"solver.distance=\"10 m\""}));
  EXPECT_NEAR(twice.wall_s, 2 * small.wall_s, 1e-9 * small.wall_s);
  double last = 0;
  for (double n = 1e3; n < 1e7; n *= 1.5) {
    EXPECT_GE(raildyn::wall_per_dof_and_step(n), last) << n;
    last = raildyn::wall_per_dof_and_step(n);
  }
}

}  // namespace
