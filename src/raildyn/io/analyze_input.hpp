#pragma once
/// @file
/// The input side of `raildyn analyze` (docs/analysis.md §4): the options
/// (AnalyzeOptions, filled by app/main.cpp or a caller) and the signal read
/// from one column of a CSV file — raildyn's own timeseries.csv or any
/// measured signal (accelerations, forces, roughness). The analyses are in
/// commands/analyze.hpp, the files written in io/analyze_writer.hpp.
///
/// Conventions
///   - The signal x_n, n = 0 … N−1, is column `column` of `signal_file`
///     (signal_csv.hpp). Sample n is at t_n = t_0 + n/fs [s]: fs and t_0 come
///     from the time column (uniform spacing required), or fs from
///     `sample_rate` with t_0 = 0. All output times are on this axis.
///   - "unit" is the unit of x, used only to name columns and JSON keys
///     (`psd_N2_per_Hz`, `max_N`): from `unit` if given, else from a
///     raildyn-style column-name suffix (…_N, …_m, …_m_per_s, …_m_per_s2,
///     …_Pa), else "unit". No value is ever converted.

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace raildyn {

/// --psd: Welch PSD (analysis/spectrum.hpp, welch_psd). Also used by --octave --from-psd.
struct AnalyzePsdOptions {
  bool enabled = false;                    ///< write psd.csv
  std::optional<double> segment_duration;  ///< segment length [s] (--segment); L = round(T·fs)
  /// Segment length L [samples] (--segment-samples). Default (neither this nor
  /// segment_duration): the largest power of two ≤ N/8, at least 8, which gives
  /// 15 to 31 half-overlapping segments.
  std::optional<std::size_t> segment_samples;
  double overlap = 0.5;          ///< overlap fraction in [0, 1) (--overlap)
  std::string window = "hann";   ///< rectangular, hann, hamming, blackman (--window)
  std::string detrend = "mean";  ///< none, mean (constant), linear (--detrend)
};

/// --octave: one-third-octave band levels (analysis/octave.hpp).
struct AnalyzeOctaveOptions {
  bool enabled = false;             ///< write octave.csv
  std::optional<double> reference;  ///< level reference [unit] (--reference); default by unit: N 1e-6,
                                    ///< m 1e-12, m_per_s 1e-9, m_per_s2 1e-6, Pa 20e-6, otherwise 1
  std::optional<double> f_min;      ///< lowest nominal band centre [Hz] (--fmin); default: the lowest band
                                    ///< at least one spectral bin wide
  std::optional<double> f_max;      ///< highest nominal band centre [Hz] (--fmax); default: the highest band
                                    ///< whose upper edge is ≤ the highest spectral frequency (fs/2)
  bool from_psd = false;            ///< integrate the Welch PSD (AnalyzePsdOptions) instead of one DFT of the
                                    ///< whole record (--from-psd)
};

/// --cwt: Morlet continuous wavelet transform (analysis/wavelet.hpp).
struct AnalyzeCwtOptions {
  bool enabled = false;                   ///< write cwt_power.csv, cwt_coi.csv, cwt_global.csv
  std::optional<double> f_min;            ///< lowest frequency [Hz] (--fmin); default max(f_max/1000, 3/T),
                                          ///< T = N/fs (below 2.74/T every coefficient is inside the COI)
  std::optional<double> f_max;            ///< highest frequency [Hz] (--fmax); default fs/4, at most fs/2
  std::size_t n_frequencies = 64;         ///< number of log-spaced frequencies, ≥ 2 (--nfreq)
  double omega0 = 6.0;                    ///< Morlet ω0 in [5, 1000] (--omega0)
  std::optional<double> at;               ///< time of a local spectrum [s] (--at): writes cwt_local.csv
  std::optional<std::size_t> decimation;  ///< keep every m-th time column (--decimate); default
                                          ///< ⌈N/8192⌉ (at most 8192 rows in cwt_power.csv)
};

/// --lowpass-max: extremes of the low-pass-filtered signal vs cut-off (analysis/filter.hpp).
struct AnalyzeLowpassOptions {
  bool enabled = false;                        ///< write lowpass_max.csv
  std::optional<std::vector<double>> cutoffs;  ///< cut-off frequencies [Hz] (--cutoffs), each < fs/2;
                                               ///< default those of 100, 200, 500, 1000, 2000 Hz below fs/2
  int order = 4;                               ///< Butterworth order ≥ 1 (--order)
  bool causal = false;                         ///< causal filter instead of zero-phase (--causal)
};

/// --indicators: impact indicators (analysis/indicators.hpp) into summary.json.
struct AnalyzeIndicatorOptions {
  bool enabled = false;                                    ///< add "indicators" to summary.json
  std::optional<double> static_level;                      ///< P_s [unit] (--static); default estimated
  std::optional<std::pair<double, double>> static_window;  ///< [t0, t1] [s] for the P_s median (--window-static)
  std::optional<double> onset;                             ///< onset time [s] (--onset); default detected
  std::optional<double> p2_cutoff;                         ///< P2 low-pass cut-off [Hz] (--p2-cutoff), default 200
};

/// Everything `raildyn analyze` needs; defaults are those of the command line.
struct AnalyzeOptions {
  std::string signal_file;                 ///< CSV file with a header row
  std::string column;                      ///< column to analyse
  std::optional<double> sample_rate;       ///< fs [Hz] (--fs); then t_0 = 0 and no time column is read
  std::optional<std::string> time_column;  ///< time column [s] (--time-column); default "t_s" if present
  std::optional<std::string> unit;         ///< unit name for headers (--unit, letters, digits, '_')
  std::string output;                      ///< output folder (-o)
  bool overwrite = false;                  ///< replace an existing output folder (--force)
  AnalyzePsdOptions psd;
  AnalyzeOctaveOptions octave;
  AnalyzeCwtOptions cwt;
  AnalyzeLowpassOptions lowpass;
  AnalyzeIndicatorOptions indicators;
};

/// The signal to analyse, on its time axis.
struct AnalyzeSignal {
  std::vector<double> x;    ///< samples [unit]
  double fs = 0;            ///< sample rate [Hz]
  double t0 = 0;            ///< time of sample 0 [s]
  std::string time_source;  ///< "column 't_s'" or "--fs"
  std::string time_column;  ///< empty with --fs
  std::string unit;         ///< unit name for headers
  std::string context;      ///< "file: column 'name'" for messages
  double t_end() const { return t0 + static_cast<double>(x.size() - 1) / fs; }
};

/// Shortest signal accepted [samples].
inline constexpr std::size_t kAnalyzeMinSamples = 16;

/// Reads column `o.column` (and the time column) of `o.signal_file`; a note
/// is appended to `notes` if --unit contradicts the column name.
/// @throws InputError: unreadable or malformed file, unknown column (the
/// message lists the available ones), both --fs and --time-column, bad --fs,
/// no time column, the time column analysed, non-uniform time column, fewer
/// than kAnalyzeMinSamples samples, a bad --unit.
AnalyzeSignal read_analyze_signal(const AnalyzeOptions& o, std::vector<std::string>& notes);

/// Refuses an output folder that is empty or contains (or is) the signal file
/// (committing it would delete the input). @throws InputError.
void check_analyze_output(const AnalyzeOptions& o);

/// Unit from a raildyn-style column-name suffix: "F_w1_N" → "N",
/// "rail_dip_a_m_per_s2" → "m_per_s2", "x_m" → "m"; "" if none matches.
std::string unit_from_column_name(const std::string& column);

/// The square of a unit name, factor by factor: "N" → "N2", "m_per_s2" →
/// "m2_per_s4", "N_m" → "N2_m2", "unit" → "unit2".
std::string squared_unit(const std::string& unit);

}  // namespace raildyn
