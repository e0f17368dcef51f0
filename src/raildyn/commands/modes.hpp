#pragma once
/// @file
/// `raildyn modes CASE -o OUT`: real (undamped) modes of the finite FE track
/// (docs/theory.md §9, docs/input.md §9), their energy shares, the classic
/// resonances named among them (solver/modes.hpp classic_resonances) and, on
/// request, the complex modes of the damped track (§9.1). The result is a
/// ModesResult (io/modes_writer.hpp, which also lists the files written).

#include <nlohmann/json.hpp>
#include <string>

#include "raildyn/io/modes_writer.hpp"
#include "raildyn/solver/complex_modes.hpp"
#include "raildyn/solver/modes.hpp"

namespace raildyn {

/// `--complex`: the complex modes in the same band [f_min, f_max] as the real modes.
struct ComplexModesRequest {
  bool enabled = false;
  ComplexModeOptions options;  ///< f_min/f_max are taken from the ModeOptions
  bool shapes = false;         ///< also write complex_mode_shapes.csv
};

/// What `raildyn modes` is asked.
struct ModesRequest {
  TrackSpec track;
  ModeOptions options;
  ComplexModesRequest complex;
};

/// Computes the modes (no files). @throws InputError (bad options: fmin < 0,
/// fmax ≤ fmin, count < 0, neither a finite fmax nor a count, --complex
/// without a finite fmax, bad --decay-max/--real-max, complex options without
/// --complex), NumericalError.
ModesResult compute_modes(const ModesRequest& request);

/// The command: checks the options, claims OUT, computes, writes OUT
/// (temporary name, moved into place at the end) and returns the result.
/// @throws as compute_modes, InputError (OUT exists without overwrite),
/// std::runtime_error (writing).
ModesResult modes_command(const ModesRequest& request, const CaseEcho& echo, const std::string& out, bool overwrite);

}  // namespace raildyn
