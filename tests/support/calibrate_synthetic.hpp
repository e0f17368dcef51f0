#pragma once
// Synthetic calibration cases for the tests of `raildyn calibrate`
// (tests/cli/test_calibrate_fit.cpp, tests/regression/test_calibrate_coverage.cpp):
// a uniform track with up to six parameters to fit, measured files written
// with placeholder values (the reader needs files), and synthesise(), which
// replaces the measured values by raildyn's model at the true values plus
// Gaussian noise.

#include <fmt/format.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "raildyn/commands/calibrate.hpp"

#include "cli.hpp"

namespace raildyn::testing::calibrate {

namespace fs = std::filesystem;
using raildyn::CalibrateDataKind;
using raildyn::LoadedCalibrateCase;

/// The true values of the six parameters (SI) and their keys, units as in the case.
struct Truth {
  const char* key;
  double value;
  const char* start;   // the start value as written (≈ 1.3 or 0.8 × the true value)
  const char* bounds;  // TOML array
};
inline const std::vector<Truth> kTruth = {
    {"track.pad.stiffness", 180e6, "\"230 MN/m\"", "[\"20 MN/m\", \"2 GN/m\"]"},
    {"track.ballast.stiffness", 80e6, "\"65 MN/m\"", "[\"10 MN/m\", \"1 GN/m\"]"},
    {"track.pad.damping", 30e3, "\"40 kN s/m\"", "[\"2 kN s/m\", \"500 kN s/m\"]"},
    {"track.ballast.damping", 60e3, "\"48 kN s/m\"", "[\"5 kN s/m\", \"1 MN s/m\"]"},
    {"track.sleeper.mass", 125, "\"160 kg\"", "[\"20 kg\", \"1000 kg\"]"},
    {"track.rail.bending_stiffness", 6.4e6, "\"5.2 MN m^2\"", "[\"1 MN m^2\", \"50 MN m^2\"]"},
};

/// One measured data set of the case: name, kind, points and band.
struct Set {
  std::string name, kind = "frf", excitation = "sleeper", response = "sleeper";
  std::string band = "[\"50 Hz\", \"2 kHz\"]";
};

inline const Set kDirect{"direct"};
inline const Set kTransfer{"transfer", "frf", "sleeper", "midspan"};
inline const Set kFarTransfer{"far_transfer", "frf", "sleeper", "far"};
inline const Set kDecay{"decay", "decay_rate", "", "", "[\"100 Hz\", \"2 kHz\"]"};

/// Writes the placeholder data files into `dir` and returns the case text.
inline std::string case_text(const fs::path& dir, std::size_t parameters, const std::vector<Set>& sets,
                             int frequencies) {
  std::string frf = "f_Hz,abs_m_per_N,phase_rad\n";
  for (int k = 0; k < frequencies; ++k)
    frf += fmt::format("{:.17g},1e-9,0\n", 50 * std::pow(40.0, k / (frequencies - 1.0)));
  raildyn::testing::write_text(dir / "frf.csv", frf);
  std::string decay = "f_nominal_Hz,decay_rate_dB_per_m\n";
  for (const auto& b : raildyn::analysis::third_octave_bands(100, 2000)) decay += fmt::format("{},1\n", b.nominal);
  raildyn::testing::write_text(dir / "decay.csv", decay);

  std::string t = R"(title = "calibration test"
[track]
bays = 40
spacing = "0.65 m"
elements_per_bay = 6
ends = "clamped"
[track.rail]
model = "timoshenko"
bending_stiffness = "6.4 MN m^2"
mass_per_length = "60 kg/m"
shear_stiffness = "250 MN"
rotary_inertia = "0.24 kg m"
[track.pad]
stiffness = "120 MN/m"
damping = "25 kN s/m"
[track.sleeper]
mass = "125 kg"
[track.ballast]
stiffness = "100 MN/m"
damping = "82 kN s/m"
[receptance]
rail = "infinite"
f_min = "50 Hz"
f_max = "2 kHz"
excitation = ["sleeper"]
[[receptance.point]]
name = "sleeper"
at = "sleeper 20"
[[receptance.point]]
name = "midspan"
at = "midspan 20"
[[receptance.point]]
name = "far"
at = "midspan 23"
[calibrate]
rail = "infinite"
starts = 1
)";
  for (std::size_t i = 0; i < parameters; ++i)
    t += fmt::format("[[calibrate.parameter]]\nkey = \"{}\"\nstart = {}\nbounds = {}\n", kTruth[i].key, kTruth[i].start,
                     kTruth[i].bounds);
  for (const Set& s : sets) {
    t += fmt::format("[[calibrate.data]]\nname = \"{}\"\nkind = \"{}\"\nfile = \"{}\"\nband = {}\n", s.name, s.kind,
                     s.kind == "frf" ? "frf.csv" : "decay.csv", s.band);
    if (s.kind == "frf") t += fmt::format("excitation = \"{}\"\nresponse = \"{}\"\n", s.excitation, s.response);
  }
  return t;
}

inline LoadedCalibrateCase load(const std::string& prefix, std::size_t parameters, const std::vector<Set>& sets,
                                int frequencies = 40) {
  const fs::path dir = raildyn::testing::scratch(prefix);
  return raildyn::load_calibrate_case_text(case_text(dir, parameters, sets, frequencies), (dir / "case.toml").string());
}

inline std::vector<double> truth(std::size_t n) {
  std::vector<double> v;
  for (std::size_t i = 0; i < n; ++i) v.push_back(kTruth[i].value);
  return v;
}

/// Replaces the measured values of c by the model at `p` with Gaussian noise
/// of `noise_dB` on |H| (and on DR), and noise_dB / 8.686 rad on the phase.
inline void synthesise(LoadedCalibrateCase& c, const std::vector<double>& p, double noise_dB, unsigned seed) {
  const auto model = raildyn::calibration_model(c, p);
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (std::size_t s = 0; s < c.calibrate.data.size(); ++s) {
    raildyn::CalibrateData& d = c.calibrate.data[s];
    for (std::size_t k = 0; k < d.f.size(); ++k) {
      const std::complex<double> h = model[s][k];
      const double level = d.kind == CalibrateDataKind::decay_rate ? h.real() : std::abs(h);
      d.magnitude[k] = level * std::pow(10.0, noise_dB * n01(gen) / 20);
      if (!d.phase.empty()) d.phase[k] = std::arg(h) + noise_dB / (20 / std::numbers::ln10) * n01(gen);
    }
  }
}

}  // namespace raildyn::testing::calibrate
