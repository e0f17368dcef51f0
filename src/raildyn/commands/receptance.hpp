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
/// receptance.peak_prominence [dB] (analysis::spectrum_extremes); the peaks
/// of a finite track are classified as resonances or standing waves
/// (classify_frf_peaks, docs/theory.md §9.2). Optionally the EN 15461 decay
/// rate (solver/decay_rate.hpp) and the dynamic support stiffness.
///
/// Threads: `threads` ≥ 1 workers share the frequencies; the results are
/// bit-identical for any thread count (except wall_s and threads).

#include <string>
#include <vector>

#include "raildyn/io/case_reader.hpp"
#include "raildyn/io/receptance_writer.hpp"

namespace raildyn {

/// Relative frequency window within which a peak of the infinite periodic
/// track is the counterpart of a finite-track peak: |ln(f / f_ref)| ≤ ln(1 + w).
inline constexpr double kPeakMatchWindow = 0.05;

/// Kinds of the peaks `finite_f` [Hz] of one finite-track FRF, given the peaks
/// `reference_f` [Hz] of the same FRF of the infinite periodic track
/// continuing it (docs/theory.md §9.2): every reference peak claims the
/// finite peak nearest to it in ln f, if that lies within `window`
/// (kPeakMatchWindow); a claimed peak is a resonance, every other peak a
/// standing wave between the track's ends (the infinite track has no ends).
std::vector<FrfPeakKind> classify_frf_peaks(const std::vector<double>& finite_f, const std::vector<double>& reference_f,
                                            double window = kPeakMatchWindow);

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
