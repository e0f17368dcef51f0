#pragma once
/// @file
/// Reading a case for `raildyn freq` (docs/input.md §11): a `raildyn run` case
/// without the need for [solver] and [[irregularity]]: [track], [vehicle] and
/// [contact] read exactly as for `raildyn run`, plus a [freq] table (FreqSpec).
/// The command is commands/freq.hpp.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "raildyn/simulation/case.hpp"
#include "raildyn/solver/frequency_response.hpp"
#include "raildyn/solver/moving_irregularity.hpp"

namespace raildyn {

/// The [freq] table (docs/input.md §11).
struct FreqSpec {
  FrequencyGrid grid{10, 2000, 1000, false};  ///< defaults of docs/input.md §11.2
  RailRepresentation rail = RailRepresentation::infinite;
  double x_leading = 0;             ///< rail position of the leading wheel [m]
  std::string at;                   ///< how it was given: "sleeper K", "midspan K", "x", "vehicle.position"
  double roughness = 1e-6;          ///< roughness amplitude for the `_N` columns [m]
  double peak_prominence_dB = 1.0;  ///< extremes reported in summary.json
};

/// A case for `raildyn freq` as read, with the effective input.
struct LoadedFreqCase {
  std::string title;
  CaseSpec spec;  ///< track, vehicle and contact (solver and irregularities unused)
  FreqSpec freq;
  std::vector<std::string> notes;
  nlohmann::ordered_json effective;
};

/// Reads a freq case file with the overrides "a.b.c=value" applied. [solver],
/// [[irregularity]], [output], [postprocess] and [receptance] may be present
/// and are ignored (not checked), with a note. @throws InputError.
LoadedFreqCase load_freq_case(const std::string& path, const std::vector<std::string>& overrides = {});

/// Same, from TOML text; `name` is used as the file name in messages.
LoadedFreqCase load_freq_case_text(const std::string& text, const std::string& name,
                                   const std::vector<std::string>& overrides = {});

/// The wheel positions x_j = x_leading + offset_j [m] of a loaded case.
std::vector<double> freq_wheel_positions(const LoadedFreqCase& c);

}  // namespace raildyn
