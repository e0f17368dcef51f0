#pragma once
/// @file
/// `raildyn analyze`: the signal-analysis toolkit of raildyn/analysis applied
/// to one column of a CSV file (docs/analysis.md §4). The request is an
/// AnalyzeOptions (io/analyze_input.hpp: options, conventions, how the signal
/// is read); the result an AnalyzeResult (io/analyze_writer.hpp: the files).
///
/// Analyses: statistics always; --psd Welch PSD (analysis/spectrum.hpp);
/// --octave one-third-octave band levels from one DFT of the mean-removed
/// record or from the Welch PSD (analysis/octave.hpp); --cwt Morlet wavelet
/// power with its cone of influence and global/local spectra
/// (analysis/wavelet.hpp); --lowpass-max extremes of the low-pass-filtered
/// signal per cut-off (analysis/filter.hpp); --indicators impact indicators
/// (analysis/indicators.hpp). Every analysis is computed before anything is
/// written; the output folder is written under a temporary name and renamed
/// into place at the end, so an error never leaves a partial result.
///
/// Errors: every bad input — unreadable or malformed file, unknown column,
/// non-uniform time column, signal shorter than 16 samples, a frequency at or
/// above the Nyquist frequency fs/2, an existing output folder without
/// `overwrite` — throws InputError with a message naming the file and the
/// option (e.g. "sig.csv: column 'F_N': --cutoffs: 6000 Hz must be below the
/// Nyquist frequency fs/2 = 5000 Hz"). Failure to write throws std::runtime_error.

#include <string>
#include <vector>

#include "raildyn/io/analyze_input.hpp"
#include "raildyn/io/analyze_writer.hpp"

namespace raildyn {

/// Runs the analyses of `o` on `signal` (read by read_analyze_signal); `notes`
/// (from reading) are continued into AnalyzeResult::notes. No files.
/// @throws InputError.
AnalyzeResult compute_analyze(const AnalyzeOptions& o, AnalyzeSignal signal, std::vector<std::string> notes);

/// The command: checks the options (at least one analysis, a signal file, an
/// output folder not holding the signal), reads the signal, claims the output
/// folder, computes, writes (summary.json, and the CSV files of the analyses)
/// and returns the result. @throws InputError (nothing is written),
/// std::runtime_error if writing fails.
AnalyzeResult analyze(const AnalyzeOptions& o);

}  // namespace raildyn
