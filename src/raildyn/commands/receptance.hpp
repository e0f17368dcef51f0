#pragma once
/// @file
/// `raildyn receptance CASE -o OUT`: frequency response functions of the track
/// (docs/theory.md §7, docs/input.md §8). The request is the case read by
/// load_track_case() (io/case_reader.hpp); the result is a ReceptanceResult
/// (io/receptance_writer.hpp, which also lists the files written).
///
/// Computed: for every FRF pair (excitation point e, response point r) and
/// every frequency f of the grid, the receptance
///     α_re(f) = w(x_r) / F(x_e)   [m/N]  for a harmonic force F e^{iωt}, ω = 2πf,
/// by solving (K + iωC − ω²M) u = N(x_e) F (solver/frequency_response.hpp) on
/// the finite FE track, or from the Floquet waves of the infinite periodic
/// track with receptance.rail = "infinite", and from it, exactly, mobility
/// iω α [m/(s N)] and accelerance −ω² α [m/(s² N)]. Displacements and forces
/// positive downwards (docs/theory.md §0), so α(f → 0) is the (positive)
/// static deflection per unit force. Per FRF and quantity, the resonances
/// (peaks) and antiresonances (troughs) of |H| with prominence ≥
/// receptance.peak_prominence [dB] (analysis::spectrum_extremes). Optionally the EN 15461 decay
/// rate (solver/decay_rate.hpp) and the dynamic support stiffness.
///
/// Threads: `threads` ≥ 1 workers share the frequencies; the results are
/// bit-identical for any thread count (except wall_s and threads).

#include <string>
#include <vector>

#include "raildyn/io/case_reader.hpp"
#include "raildyn/io/receptance_writer.hpp"

namespace raildyn {

/// Computes everything `raildyn receptance` reports for `c` (no files).
/// @throws InputError (bad thread count), NumericalError (singular dynamic stiffness).
ReceptanceResult compute_receptance(const LoadedTrackCase& c, int threads);

/// The command: claims OUT (before computing, so that an existing folder is
/// refused at once), computes, writes OUT (io/receptance_writer.hpp) under a
/// temporary name and moves it into place; nothing is left behind on failure.
/// `case_file` is echoed in summary.json.
/// @throws InputError (existing `out` without `overwrite`, bad thread count),
/// NumericalError (singular dynamic stiffness), std::runtime_error (writing).
ReceptanceResult receptance_command(const LoadedTrackCase& c, const std::string& case_file, const std::string& out,
                                    bool overwrite, int threads);

}  // namespace raildyn
