#pragma once
/// @file
/// Reading a case from TOML (docs/input.md is the reference of every key).
///
/// Values are SI numbers or strings with units ("120 MN/m"). Validation is
/// strict: unknown keys, missing required keys, wrong types, unparsable or
/// wrong-dimension units and non-physical values throw InputError with a
/// message of the form
///     case.toml:14: track.pad.stiffness = -2e8: must be > 0 [N/m]
/// Command-line overrides (`--set a.b.c=value`) are applied to the parsed
/// document before it is read; errors in them name the override.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "raildyn/simulation/case.hpp"
#include "raildyn/solver/frequency_response.hpp"

namespace raildyn {

/// A case as read, plus the effective input (every value used, in SI, with
/// defaults filled in) for the summary.
struct LoadedCase {
  CaseSpec spec;
  nlohmann::ordered_json effective;
};

/// Reads the case file `path` with the overrides "a.b.c=value" applied.
/// @throws InputError.
LoadedCase load_case(const std::string& path, const std::vector<std::string>& overrides = {});

/// Same, from TOML text; `name` is used as the file name in messages.
LoadedCase load_case_text(const std::string& text, const std::string& name,
                          const std::vector<std::string>& overrides = {});

/// A track-only case for `raildyn receptance`: the [track] tables (read exactly
/// as for `raildyn run`) and [receptance] (docs/input.md §8). [vehicle],
/// [contact], [solver], [output], [postprocess] and [[irregularity]] are
/// optional and ignored (not checked), with a note.
struct LoadedTrackCase {
  std::string title;
  TrackSpec track;            ///< with a rail node at every FRF point (extra_nodes)
  ReceptanceSpec receptance;  ///< points resolved to x [m]
  std::vector<std::string> notes;
  nlohmann::ordered_json effective;  ///< effective input of [track] and [receptance]
};

/// Reads a track-only case file with the overrides applied. Other tables of a
/// time-domain case may be present and are ignored with a note. With
/// `receptance_required` false (e.g. for `raildyn modes`) the [receptance]
/// table is optional (still validated when present). @throws InputError.
LoadedTrackCase load_track_case(const std::string& path, const std::vector<std::string>& overrides = {},
                                bool receptance_required = true);

/// Same, from TOML text; `name` is used as the file name in messages.
LoadedTrackCase load_track_case_text(const std::string& text, const std::string& name,
                                     const std::vector<std::string>& overrides = {}, bool receptance_required = true);

}  // namespace raildyn
