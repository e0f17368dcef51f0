#pragma once
// Helpers of the seed-002 (Nielsen 2008, DIFF) validation tests: run a shipped
// example through the library (raildyn::load_case + raildyn::run, exactly what
// `raildyn run` computes), read the Welch PSD of a wheel's contact force, band
// powers, PSD peaks (analysis::spectrum_peaks) and the peaks of a smoothed
// PSD ratio of two runs on the same roughness sample.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "raildyn/analysis/spectrum.hpp"
#include "raildyn/analysis/wavelet_peaks.hpp"
#include "raildyn/io/case_reader.hpp"
#include "raildyn/simulation/case.hpp"

namespace raildyn::seed002 {

inline const std::filesystem::path kExamples = std::filesystem::path(RAILDYN_SOURCE_DIR) / "examples";

/// The vehicle table of model B (one wheelset of seed 002 §3.2) at `speed`,
/// starting where the bogie's leading wheel starts: an override that replaces
/// [vehicle] of the corrugation examples (as examples/seed002_vehicle_models.toml does).
inline std::string vehicle_b(const std::string& speed) {
  return "vehicle={ model = \"B\", speed = \"" + speed +
         "\", position = \"3.9 m\", wheel = { mass = \"567.5 kg\", static_load = \"66.2 kN\", "
         "radius = \"0.44 m\", contact_mass = \"3 kg\", contact_stiffness = \"3500 MN/m\", "
         "contact_damping = \"155 kN s/m\" } }";
}

/// Runs examples/<name> (with overrides) and returns its summary (postprocess per wheel).
inline RunSummary run_example(const std::string& name, const std::vector<std::string>& overrides = {}) {
  const LoadedCase c = load_case((kExamples / name).string(), overrides);
  return run(c.spec, nullptr);
}

/// The PSD of wheel `j` (0 = w1) of a run with [postprocess] psd = true.
inline const analysis::Psd& psd_of(const RunSummary& s, std::size_t j) {
  if (j >= s.postprocess.size() || !s.postprocess[j].psd) throw std::runtime_error("run has no PSD for this wheel");
  return *s.postprocess[j].psd;
}

/// ∫ PSD df over lo ≤ f < hi [N²] (rectangle rule on the Welch bins).
inline double band_power(const analysis::Psd& p, double lo, double hi) {
  double sum = 0;
  for (std::size_t k = 0; k < p.frequency.size(); ++k)
    if (p.frequency[k] >= lo && p.frequency[k] < hi) sum += p.value[k] * p.resolution;
  return sum;
}

inline double db(double power_ratio) { return 10 * std::log10(power_ratio); }

/// Peaks of the PSD (bins with f > 0) with prominence ≥ prominence_dB in [f_min, f_max].
inline std::vector<analysis::SpectrumPeak> psd_peaks(const analysis::Psd& p, double prominence_dB, double f_min,
                                                     double f_max) {
  const std::vector<double> f(p.frequency.begin() + 1, p.frequency.end());
  const std::vector<double> v(p.value.begin() + 1, p.value.end());
  analysis::SpectrumPeakOptions o;
  o.min_prominence_dB = prominence_dB;
  o.f_min = f_min;
  o.f_max = f_max;
  return analysis::spectrum_peaks(f, v, o);
}

/// Peaks of the smoothed ratio R(f_k) = Σ_{|i−k|≤half} P_a(f_i) / Σ_{|i−k|≤half} P_b(f_i)
/// of two PSDs on the same grid (two runs over the same roughness sample: the
/// ratio cancels most of the randomness of the excitation), prominence ≥ prominence_dB.
inline std::vector<analysis::SpectrumPeak> ratio_peaks(const analysis::Psd& a, const analysis::Psd& b, std::size_t half,
                                                       double prominence_dB, double f_min, double f_max) {
  if (a.frequency != b.frequency) throw std::runtime_error("ratio_peaks: different frequency grids");
  const std::size_t n = a.frequency.size();
  std::vector<double> f, r;
  for (std::size_t k = 1; k < n; ++k) {
    const std::size_t lo = k > half ? k - half : 0, hi = std::min(n - 1, k + half);
    double sa = 0, sb = 0;
    for (std::size_t i = lo; i <= hi; ++i) sa += a.value[i], sb += b.value[i];
    f.push_back(a.frequency[k]);
    r.push_back(sa / sb);
  }
  analysis::SpectrumPeakOptions o;
  o.min_prominence_dB = prominence_dB;
  o.f_min = f_min;
  o.f_max = f_max;
  return analysis::spectrum_peaks(f, r, o);
}

/// The peak of `peaks` nearest to f (nullptr if none).
inline const analysis::SpectrumPeak* nearest(const std::vector<analysis::SpectrumPeak>& peaks, double f) {
  const analysis::SpectrumPeak* best = nullptr;
  for (const auto& p : peaks)
    if (!best || std::abs(p.frequency - f) < std::abs(best->frequency - f)) best = &p;
  return best;
}

}  // namespace raildyn::seed002
