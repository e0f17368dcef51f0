#pragma once
// Seed 001 (Tao & Zhang 2022, Table 1) model data built in code: Zhai's half
// car and the three-layer ballasted track with ballast shear coupling, with
// the SPEC §2 assumptions (Kf = 1.13e8 N/m, 2·9 m bogie centres, 2·1.2 m
// wheelbase, R = 0.43 m).

#include <string>
#include <vector>

#include "raildyn/io/case_reader.hpp"
#include "raildyn/simulation/case.hpp"
#include "seed001_track.hpp"
#include "seed001_vehicle.hpp"

namespace raildyn::testing {

/// examples/seed001_singular_defect.toml.
inline std::string seed001_example() {
  return std::string(RAILDYN_SOURCE_DIR) + "/examples/seed001_singular_defect.toml";
}

/// The example for the wavelet analysis of wheel 1's impact: the leading wheel
/// from 40 m over 7 m (0.252 s, 2520 steps of 1e-4 s; wheel 1 reaches the dip at
/// t = 5.48 m / v = 0.1973 s, and 55 ms of free vibration follow, more than the
/// wavelet's e-folding time √2 s = 30 ms at 45 Hz), a dip of length `length` [m]
/// centred on the mid-span at 45.5 m, [postprocess] with wavelet = true plus
/// `extra` overrides.
inline CaseSpec seed001_wavelet_case(double length = 0.040, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> o{"vehicle.position=\"40 m\"",
                             "solver.distance=\"7 m\"",
                             "irregularity.0.length=" + std::to_string(length),
                             "irregularity.0.start=" + std::to_string(45.5 - length / 2),
                             "postprocess.skip=0",
                             "postprocess.wavelet=true"};
  o.insert(o.end(), extra.begin(), extra.end());
  return load_case(seed001_example(), o).spec;
}

/// Time wheel 1 of seed001_wavelet_case() reaches the dip [s].
inline double seed001_wavelet_onset(double length = 0.040) { return (45.5 - length / 2 - 40.0) / (100 / 3.6); }

}  // namespace raildyn::testing
