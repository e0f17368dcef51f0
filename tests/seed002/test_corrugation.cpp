// Seed 002 target (2) (Nielsen 2008 §6, Figs. 10-12): the X2 trailer bogie
// (vehicle D = two wheelsets of type B, 2.9 m) on the corrugated rail at
// Vretstorp, track B, 160 and 197 km/h: examples/seed002_corrugation_160.toml
// and _197.toml (roughness: data/seed002_vretstorp_roughness.csv, levels
// assumed, see its header). Each test runs the shipped examples as they are
// (35100 / 28508 steps of 2.5e-5 s, about 1 s each in Release).
//
// Paper vs raildyn (docs/validation.md, "Seed 002 (DIFF): validation table"):
//   sleeper passing v/L        68 / 84 Hz        peaks at v/L (asserted ±3 Hz)
//   dominant content           500-1350 Hz       > 70 % of the 20-2000 Hz power (asserted ≥ 60 %)
//   rail modes between wheels  570 / 830 / 1100  580 / 805 / 1060 Hz at both speeds (asserted ±8 %, and
//                                                frequency-constant: 160 vs 197 km/h within 2 %)
//   P2                         ≈ 100 Hz          64 Hz: NOT reproduced (asserted 60-68 Hz, see the test)

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../support/cli.hpp"
#include "raildyn/commands/freq.hpp"
#include "seed002.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace raildyn::seed002;

constexpr double kBay = 0.65;  // sleeper spacing [m]

struct Speed {
  const char* example;
  const char* speed;
  double v;  // [m/s]
};
const Speed kSpeeds[] = {{"seed002_corrugation_160.toml", "160 km/h", 160 / 3.6},
                         {"seed002_corrugation_197.toml", "197 km/h", 197 / 3.6}};

TEST(Seed002Corrugation, SleeperPassingPeaksAtVOverL) {
  // Paper: "the sleeper passing frequency, 68 Hz at 160 km/h and 84 Hz at
  // 197 km/h, [is] visible as distinct peaks". raildyn: a PSD peak (5 Hz bins,
  // parabolic refinement) within 3 Hz of v/L for both wheels at both speeds.
  for (const Speed& s : kSpeeds) {
    SCOPED_TRACE(s.speed);
    const raildyn::RunSummary r = run_example(s.example);
    ASSERT_EQ(r.postprocess.size(), 2u);
    const double f_sp = s.v / kBay;  // 68.4 / 84.2 Hz
    for (std::size_t j = 0; j < 2; ++j) {
      SCOPED_TRACE(j == 0 ? "w1" : "w2");
      const auto peaks = psd_peaks(psd_of(r, j), 2.0, 40, 150);
      const auto* p = nearest(peaks, f_sp);
      ASSERT_NE(p, nullptr);
      std::cout << s.speed << " w" << j + 1 << ": v/L = " << f_sp << " Hz, peak at " << p->frequency << " Hz, "
                << db(p->power) << " dB re 1 N^2/Hz, prominence " << p->prominence_dB << " dB\n";
      EXPECT_NEAR(p->frequency, f_sp, 3.0);
    }
  }
}

TEST(Seed002Corrugation, DominantContentIn500To1350Hz) {
  // Paper: "the contributions to the contact force are significant in the
  // frequency range 500-1350 Hz", caused by the 4-8 cm corrugation.
  // raildyn: 77 % (160 km/h) and 80 % (197 km/h) of the 20-2000 Hz power of
  // the dynamic force lies in 500-1350 Hz; asserted ≥ 60 % for both wheels.
  for (const Speed& s : kSpeeds) {
    SCOPED_TRACE(s.speed);
    const raildyn::RunSummary r = run_example(s.example);
    for (std::size_t j = 0; j < 2; ++j) {
      const auto& p = psd_of(r, j);
      const double share = band_power(p, 500, 1350) / band_power(p, 20, 2000);
      std::cout << s.speed << " w" << j + 1 << ": 500-1350 Hz share " << share << "\n";
      EXPECT_GE(share, 0.60);
      EXPECT_LE(share, 0.95);  // not a pure tone: P2/sleeper passing and the rest are there too
      // No loss of contact on this rail (the PSD of a linearised problem).
      EXPECT_EQ(r.wheels[j].contact_loss, 0.0);
    }
  }
}

TEST(Seed002Corrugation, RailBendingModesBetweenTheWheelsAreFrequencyConstant) {
  // Paper: frequency-constant peaks near 570, 830 and 1100 Hz, bending modes of
  // the rail between the two wheels of the bogie (3, 4 and 5 half-waves over
  // the 2.9 m wheelbase); only vehicle model D can show them (§7). raildyn:
  // the smoothed PSD ratio (±3 bins = 35 Hz) of vehicle D's leading wheel to a
  // single wheelset B on the same roughness sample has its three peaks in
  // 450-1300 Hz at 580, 805, 1060 Hz (160 km/h) and 575, 805, 1060 Hz
  // (197 km/h), 4-6 dB above B. Asserted: exactly one peak of ≥ 3 dB
  // prominence within ±8 % of each paper value, D above B there by ≥ 2 dB,
  // and the same frequency at both speeds within 2 % (the excitation band
  // moves by 23 %).
  const double paper[3] = {570, 830, 1100};
  double found[2][3] = {};
  for (int i = 0; i < 2; ++i) {
    const Speed& s = kSpeeds[i];
    SCOPED_TRACE(s.speed);
    const raildyn::RunSummary d = run_example(s.example);
    const raildyn::RunSummary b = run_example(s.example, {vehicle_b(s.speed)});
    const auto peaks = ratio_peaks(psd_of(d, 0), psd_of(b, 0), 3, 3.0, 450, 1300);
    for (const auto& p : peaks)
      std::cout << s.speed << ": D/B ratio peak " << p.frequency << " Hz, " << db(p.power) << " dB, prominence "
                << p.prominence_dB << " dB\n";
    for (int m = 0; m < 3; ++m) {
      SCOPED_TRACE(paper[m]);
      int in_window = 0;
      for (const auto& p : peaks)
        if (std::abs(p.frequency / paper[m] - 1) <= 0.08) {
          ++in_window;
          found[i][m] = p.frequency;
          EXPECT_GE(db(p.power), 2.0);
        }
      EXPECT_EQ(in_window, 1);
    }
  }
  for (int m = 0; m < 3; ++m) EXPECT_NEAR(found[1][m] / found[0][m], 1.0, 0.02) << paper[m];
}

TEST(Seed002Corrugation, P2ResonanceBelowThePapers100Hz) {
  // Paper: "the so-called P2 resonance ... is observed as a wide peak at around
  // 100 Hz" (measured; DIFF at "a similar frequency"). NOT reproduced: with
  // the printed data (Mw = 567.5 kg, track B) raildyn's P2 is at 64 Hz. A
  // 567.5 kg wheel on a massless track of the static stiffness of track B at
  // the rail (119 MN/m) would resonate at sqrt(k/Mw)/2π = 73 Hz; 100 Hz needs
  // k = 224 MN/m, i.e. other data than printed (docs/validation.md). Asserted:
  //  * `raildyn freq` (freq_command) on the 160 km/h example (moving irregularity, infinite
  //    track B): the largest |ΔP/r| below 150 Hz, single wheel and bogie, at
  //    60-68 Hz (64 Hz measured);
  //  * in the 197 km/h time-domain PSD, where v/L = 84 Hz is clear of it, a
  //    separate peak at 60-70 Hz for both wheels.
  const fs::path dir = raildyn::testing::scratch("seed002_");
  const std::string file = (kExamples / "seed002_corrugation_160.toml").string();
  const raildyn::FreqResult sum =
      raildyn::freq_command(raildyn::load_freq_case(file), file, (dir / "freq").string(), true, 2);
  ASSERT_EQ(sum.wheels.size(), 2u);
  for (std::size_t j = 0; j < sum.wheels.size(); ++j) {
    const raildyn::FreqWheelResult& w = sum.wheels[j];
    for (const char* key : {"peaks", "single_peaks"}) {
      double f_best = 0, a_best = 0;
      for (const auto& p : std::string(key) == "peaks" ? w.peaks : w.single_peaks)
        if (p.f < 150 && p.magnitude > a_best) {
          a_best = p.magnitude;
          f_best = p.f;
        }
      std::cout << "w" << j + 1 << " " << key << ": P2 at " << f_best << " Hz\n";
      EXPECT_GE(f_best, 60.0) << key;
      EXPECT_LE(f_best, 68.0) << key;
    }
  }
  const raildyn::RunSummary r = run_example(kSpeeds[1].example);
  for (std::size_t j = 0; j < 2; ++j) {
    const auto peaks = psd_peaks(psd_of(r, j), 2.0, 40, 150);
    const auto* p = nearest(peaks, 64.0);
    ASSERT_NE(p, nullptr);
    std::cout << "197 km/h w" << j + 1 << ": P2 peak at " << p->frequency << " Hz\n";
    EXPECT_GE(p->frequency, 60.0);
    EXPECT_LE(p->frequency, 70.0);
  }
}

}  // namespace
