// Seed 001 (Tao & Zhang 2022 §3.2, Figs. 4 and 6): characteristic frequencies
// of wheel 1's impact force = the peaks (prominence ≥ 1 dB, outside the cone of
// influence) of the local Morlet wavelet power spectrum at a chosen time
// ([postprocess] wavelet = true, analysis/wavelet_peaks.hpp). Paper (local WPS
// at the time of P_max): f1 … f4 = 45, 100, 260, 810 Hz; f4 dominant and rising
// as the defect gets shorter, f1–f3 independent of it.
//
// raildyn's values are asserted as regressions (tolerances stated) and the
// physical identifications as closed forms (sleeper passing v/d, defect passage
// v/L); docs/validation.md "Seed 001" gives the comparison and the reasons.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../support/cli.hpp"
#include "../support/seed001.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/io/result_writer.hpp"

namespace raildyn {
namespace {

using analysis::CharacteristicFrequencies;
using analysis::SpectrumPeak;

constexpr double kSpeed = 100 / 3.6;  // [m/s]

/// Peaks of wheel 1's local spectrum number `i`, outside the COI.
std::vector<SpectrumPeak> reliable_peaks(const RunSummary& s, std::size_t i = 0) {
  std::vector<SpectrumPeak> out;
  const CharacteristicFrequencies& cf = s.postprocess.at(0).wavelet.at(i);
  for (const SpectrumPeak& p : cf.peaks)
    if (!p.in_coi) out.push_back(p);
  return out;
}

double dominant(const RunSummary& s, std::size_t i = 0) {
  const CharacteristicFrequencies& cf = s.postprocess.at(0).wavelet.at(i);
  return cf.peaks.at(cf.dominant).frequency;
}

TEST(Seed001Wps, LocalSpectrumAtTheImpactPeakHasTheSleeperPassingAndTheDefectFrequency) {
  // Paper (Fig. 4b, local WPS at 3.001 s ≈ the time of P_max): 45, 100, 260,
  // 810 Hz. raildyn at the time of P_max: two peaks only — 39.8 Hz, the
  // sleeper-passing frequency v/d (0.7 m), and the dominant 720.2 Hz (regression,
  // 2 %; the defect passage frequency v/L = 694 Hz, paper 810 Hz). Nothing with
  // ≥ 1 dB prominence between 60 and 500 Hz: the broadband forced response
  // masks the track resonances there at that instant.
  const RunSummary s = run(testing::seed001_wavelet_case(), nullptr);
  const CharacteristicFrequencies& cf = s.postprocess.at(0).wavelet.at(0);
  EXPECT_NEAR(cf.time, s.wheels[0].time_of_max, 1e-9);
  EXPECT_LT(cf.coi_frequency, 30.0);  // 0.197 s from the start, 55 ms before the end
  const auto peaks = reliable_peaks(s);
  ASSERT_EQ(peaks.size(), 2u);
  EXPECT_NEAR(peaks[0].frequency, kSpeed / 0.7, 0.02 * kSpeed / 0.7);
  EXPECT_NEAR(peaks[1].frequency, 720.2, 0.02 * 720.2);
  EXPECT_NEAR(dominant(s), peaks[1].frequency, 1e-9);
  EXPECT_GT(peaks[1].power, 3 * peaks[0].power);  // f4 dominant, as in the paper
}

TEST(Seed001Wps, FreeVibrationShowsFourCharacteristicFrequencies) {
  // 7 ms after the onset (free vibration) the local spectrum shows four peaks,
  // 39.8, 106.7, 254.6, 1191.5 Hz (regression, 2 %) against the paper's 45, 100, 260,
  // 810 Hz: the sleeper passing, the wheel-and-sleeper mode below the sleeper
  // receptance peak (150 Hz), the heavily damped rail-on-pad mode (no
  // receptance peak in raildyn), and the free pinned–pinned ringing above
  // the 1059 Hz receptance peak. At 4 and 10 ms the middle two are at
  // 114/322 and 102/227 Hz: they drift (decaying, not stationary components).
  const double t0 = testing::seed001_wavelet_onset();
  const RunSummary s =
      run(testing::seed001_wavelet_case(0.040, {"postprocess.wavelet_time=" + std::to_string(t0 + 7e-3)}), nullptr);
  const auto peaks = reliable_peaks(s);
  const std::vector<double> expected{39.8, 106.7, 254.6, 1191.5};
  ASSERT_EQ(peaks.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i)
    EXPECT_NEAR(peaks[i].frequency, expected[i], 0.02 * expected[i]) << "peak " << i;
  // The sleeper-passing ripple, constant in time, now carries the most power.
  EXPECT_NEAR(dominant(s), peaks[0].frequency, 1e-9);
}

TEST(Seed001Wps, LowestCharacteristicFrequencyIsTheSleeperPassingFrequency) {
  // f1 follows v/d with the sleeper spacing d: 39.7 Hz at 0.7 m, 46.3 Hz at
  // 0.6 m (the paper's f1 = 45 Hz is within 3 % of v/0.6 m).
  const RunSummary s =
      run(testing::seed001_wavelet_case(0.040, {"track.bays=120", "track.spacing=0.6", "irregularity.0.start=45.58"}),
          nullptr);
  const auto peaks = reliable_peaks(s);
  ASSERT_GE(peaks.size(), 2u);
  EXPECT_NEAR(peaks[0].frequency, kSpeed / 0.6, 0.02 * kSpeed / 0.6);
  EXPECT_NEAR(peaks[0].frequency, 45.0, 0.05 * 45);
}

TEST(Seed001Wps, DominantFrequencyRisesAsTheDefectGetsShorter) {
  // Paper Fig. 6: f4 rises as the defect gets shorter, f1–f3 stay. raildyn at
  // the time of P_max (regression, 2 %): L = 80, 60, 40, 30, 20 mm → f4 = 353.8,
  // 473.4, 720.2, 768.8, 1366.0 Hz (v/L = 347, 463, 694, 926, 1389 Hz); f1 = v/d
  // for every L.
  const std::vector<double> length{0.080, 0.060, 0.040, 0.030, 0.020};
  const std::vector<double> expected{353.8, 473.4, 720.2, 768.8, 1366.0};
  double previous = 0;
  for (std::size_t k = 0; k < length.size(); ++k) {
    const RunSummary s = run(testing::seed001_wavelet_case(length[k]), nullptr);
    const double f4 = dominant(s);
    EXPECT_NEAR(f4, expected[k], 0.02 * expected[k]) << "L = " << length[k];
    EXPECT_GT(f4, previous) << "L = " << length[k];
    previous = f4;
    if (length[k] >= 0.040) {
      EXPECT_NEAR(f4, kSpeed / length[k], 0.06 * kSpeed / length[k]) << "L = " << length[k];
    }
    const auto peaks = reliable_peaks(s);
    ASSERT_FALSE(peaks.empty());
    EXPECT_NEAR(peaks[0].frequency, kSpeed / 0.7, 0.02 * kSpeed / 0.7) << "L = " << length[k];
  }
}

TEST(Seed001Wps, PostprocessWritesTheLocalSpectrumFile) {
  const RunSummary s = run(testing::seed001_wavelet_case(0.040, {"postprocess.wavelet_count=50"}), nullptr);
  const std::filesystem::path dir = testing::scratch("seed001_wps_");
  write_postprocess_files(dir, s);  // the files `raildyn run` writes next to summary.json
  std::ifstream in(dir / "wavelet_local.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "f_Hz,wps_F_w1_0_N2,wps_F_w2_0_N2,wps_F_w3_0_N2,wps_F_w4_0_N2");
  std::size_t rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, 50u);
  const nlohmann::ordered_json j =
      summary_json(s, testing::seed001_wavelet_case(0.040, {"postprocess.wavelet_count=50"}),
                   nlohmann::ordered_json::object(), "seed001.toml");
  const auto& w = j["postprocess"]["w1"]["wavelet"];
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0]["at"], "peak");
  EXPECT_EQ(w[0]["column"], "wps_F_w1_0_N2");
  EXPECT_NEAR(w[0]["dominant_f_Hz"].get<double>(), 720.2, 0.03 * 720.2);
}

TEST(Seed001Wps, BadWaveletInputIsRejectedWithTheKey) {
  auto message = [](const std::vector<std::string>& o) {
    try {
      testing::seed001_wavelet_case(0.040, o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({"postprocess.wavelet_time=\"top\""}).find("postprocess.wavelet_time = \"top\": expected \"peak\""),
            std::string::npos);
  EXPECT_NE(message({"postprocess.wavelet_time=1.0"}).find("outside the analysed record"), std::string::npos);
  EXPECT_NE(message({"postprocess.wavelet_f_max=\"3 kHz\""}).find("must be <= 1/(4 time_step) = 2500 Hz"),
            std::string::npos);
  EXPECT_NE(message({"postprocess.wavelet_f_min=\"3 kHz\""}).find("must be below wavelet_f_max"), std::string::npos);
  EXPECT_NE(message({"postprocess.wavelet_count=2"}).find("wavelet_count"), std::string::npos);
  EXPECT_NE(message({"postprocess.wavelet=false", "postprocess.wavelet_count=50"}).find("only with wavelet = true"),
            std::string::npos);
  // A list of times is accepted; "peak" is the default.
  EXPECT_EQ(message({"postprocess.wavelet_time=[0.1, \"0.2 s\"]"}), "no error");
  const CaseSpec c = testing::seed001_wavelet_case();
  ASSERT_EQ(c.postprocess.wavelet_times.size(), 1u);
  EXPECT_TRUE(std::isnan(c.postprocess.wavelet_times[0]));
}

}  // namespace
}  // namespace raildyn
