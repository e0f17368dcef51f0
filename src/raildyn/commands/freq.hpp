#pragma once
/// @file
/// `raildyn freq CASE -o OUT`: the moving-irregularity model of N wheels on one
/// rail in the frequency domain (solver/moving_irregularity.hpp,
/// docs/theory.md §10, docs/input.md §11). The request is the case read by
/// load_freq_case() (io/read_freq.hpp); the result a FreqResult
/// (io/freq_writer.hpp, which also lists the files written).
///
/// The wheels stand still with the leading wheel at freq.at / freq.x (default:
/// vehicle.position) and the others at their vehicle offsets; the roughness
/// moves under them at vehicle.speed; the static contact forces P0 are the
/// vehicle's static wheel loads, and k_H = 1.5 C_H^{2/3} P0^{1/3} with C_H
/// from [contact]. Per wheel: the peaks and troughs of |ΔP_j/r_j| and of the
/// single-wheel force (analysis::spectrum_extremes), and for two or more
/// wheels the coupling peaks (maxima of |ΔP_j/ΔP_j,single| in dB, prominence
/// ≥ 0.1 dB) with their median spacing, compared with V/a.

#include <string>

#include "raildyn/io/freq_writer.hpp"
#include "raildyn/io/read_freq.hpp"

namespace raildyn {

/// The vehicle's contact-point receptance G_w(ω) used by `raildyn freq`.
/// @throws InputError for a vehicle model it cannot represent; the returned
/// function throws NumericalError.
WheelReceptance freq_wheel_receptance(const CaseSpec& c);

/// Computes the model for `c` (no files). `threads` ≥ 1 workers share the
/// frequencies; the result is bit-identical for any thread count.
/// @throws InputError (bad thread count, vehicle), NumericalError.
FreqResult compute_freq(const LoadedFreqCase& c, int threads);

/// The command: claims OUT first, computes, writes OUT (temporary name, moved
/// into place at the end) and returns the result. @throws InputError (OUT
/// exists without overwrite, bad thread count), NumericalError, std::runtime_error.
FreqResult freq_command(const LoadedFreqCase& c, const std::string& case_file, const std::string& out, bool overwrite,
                        int threads);

}  // namespace raildyn
