#pragma once
/// @file
/// The result of `raildyn analyze` (commands/analyze.hpp computes it) and how
/// it is written (docs/analysis.md §4): summary.json always, and psd.csv,
/// octave.csv, cwt_power.csv / cwt_coi.csv / cwt_global.csv (cwt_local.csv),
/// lowpass_max.csv as requested. Every output name (file, column, JSON key)
/// is spelled here and nowhere else; column and key names carry the signal's
/// unit (io/analyze_input.hpp). Writing throws std::runtime_error.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "raildyn/analysis/filter.hpp"
#include "raildyn/analysis/indicators.hpp"
#include "raildyn/analysis/octave.hpp"
#include "raildyn/analysis/spectrum.hpp"
#include "raildyn/analysis/statistics.hpp"
#include "raildyn/analysis/wavelet.hpp"
#include "raildyn/io/analyze_input.hpp"
#include "raildyn/io/result_writer.hpp"

namespace raildyn {

/// Statistics of the whole record.
struct AnalyzeStatistics {
  double mean = 0, rms = 0, peak = 0;  ///< [unit]
  analysis::Extremes extremes;
  std::vector<double> percent;      ///< the percentile levels [%]
  std::vector<double> percentiles;  ///< [unit], per level
};

/// Welch PSD and the options it was computed with.
struct AnalyzePsdResult {
  analysis::Psd psd;
  analysis::WelchOptions welch;
  std::size_t peak_index = 1;  ///< largest PSD value above bin 0
  double integral = 0;         ///< ∫ PSD df over the whole range [unit²]
};

/// One-third-octave band levels.
struct AnalyzeOctaveResult {
  analysis::BandSpectrum spectrum;
  double resolution = 0;  ///< [Hz] bin spacing of the spectrum the bands were formed from
  std::string method;     ///< "fft" or "psd"
};

/// Morlet wavelet power.
struct AnalyzeCwtResult {
  analysis::CwtResult result;
  std::vector<double> global, global_outside_coi, local;
  std::optional<double> at;  ///< --at [s]
  double local_time = 0;     ///< [s] time of the column used for --at
};

/// Extremes of the low-pass-filtered signal.
struct AnalyzeLowpassResult {
  std::vector<analysis::LowpassExtremum> extrema;
  int order = 0;
  bool zero_phase = true;
};

/// Impact indicators.
struct AnalyzeIndicatorsResult {
  analysis::ImpactIndicators indicators;
  double p2_cutoff_Hz = 0;
  double contact_loss_threshold = 0;  ///< [unit]
};

/// Everything `raildyn analyze` computed.
struct AnalyzeResult {
  std::string signal_file, column;
  AnalyzeSignal signal;
  AnalyzeStatistics statistics;
  std::optional<AnalyzePsdResult> psd;  ///< with --psd or --octave --from-psd
  bool psd_file = false;                ///< --psd: psd.csv written
  std::optional<AnalyzeOctaveResult> octave;
  std::optional<AnalyzeCwtResult> cwt;
  std::optional<AnalyzeLowpassResult> lowpass;
  std::optional<AnalyzeIndicatorsResult> indicators;
  std::vector<std::string> files;  ///< written besides summary.json, in order
  std::vector<std::string> notes;  ///< for the user (stderr and summary.json)
};

/// The files of `r`'s analyses besides summary.json, in order.
std::vector<std::string> analyze_files(const AnalyzeResult& r);

/// The summary document (summary.json).
nlohmann::ordered_json analyze_summary(const AnalyzeResult& r);

/// Writes r.files and summary.json into `folder` (not committed).
void write_analyze(const OutputFolder& folder, const AnalyzeResult& r);

}  // namespace raildyn
