#include "raildyn/io/analyze_writer.hpp"
#include "raildyn/core/version.hpp"

#include <fmt/format.h>

#include <cmath>

namespace raildyn {

namespace an = raildyn::analysis;
using json = nlohmann::ordered_json;

namespace {

constexpr const char* kPsdFile = "psd.csv";
constexpr const char* kOctaveFile = "octave.csv";
constexpr const char* kCwtPowerFile = "cwt_power.csv";
constexpr const char* kCwtCoiFile = "cwt_coi.csv";
constexpr const char* kCwtGlobalFile = "cwt_global.csv";
constexpr const char* kCwtLocalFile = "cwt_local.csv";
constexpr const char* kLowpassFile = "lowpass_max.csv";

/// JSON number, or null for NaN / ±inf (JSON has neither).
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::vector<std::string> cwt_files(const AnalyzeCwtResult& c) {
  std::vector<std::string> f = {kCwtPowerFile, kCwtCoiFile, kCwtGlobalFile};
  if (c.at) f.push_back(kCwtLocalFile);
  return f;
}

/// Header label of a frequency: 6 significant digits ("250", "1234.57").
std::string frequency_label(double f) { return fmt::format("{:.6g}", f); }

json statistics_json(const AnalyzeStatistics& st, const std::string& u) {
  json j;
  j["mean_" + u] = st.mean;
  j["rms_" + u] = st.rms;
  j["peak_" + u] = st.peak;
  j["max_" + u] = st.extremes.max.value;
  j["t_max_s"] = st.extremes.max.time;
  j["min_" + u] = st.extremes.min.value;
  j["t_min_s"] = st.extremes.min.time;
  json pj;
  for (std::size_t k = 0; k < st.percent.size(); ++k) pj[fmt::format("p{:g}", st.percent[k])] = st.percentiles[k];
  j["percentiles_" + u] = pj;
  return j;
}

json psd_json(const AnalyzePsdResult& r, const AnalyzeSignal& s) {
  const std::string u2 = squared_unit(s.unit);
  const an::Psd& p = r.psd;
  json j;
  j["file"] = kPsdFile;
  j["segment_samples"] = r.welch.segment_length;
  j["segment_s"] = static_cast<double>(r.welch.segment_length) / s.fs;
  j["overlap_samples"] = p.overlap;
  j["segments"] = p.segments;
  j["window"] = an::to_string(r.welch.window);
  j["detrend"] = an::to_string(r.welch.detrend);
  j["resolution_Hz"] = p.resolution;
  j["enbw_Hz"] = p.enbw;
  j["peak_frequency_Hz"] = p.frequency[r.peak_index];
  j["peak_psd_" + u2 + "_per_Hz"] = p.value[r.peak_index];
  j["integral_" + u2] = r.integral;
  return j;
}

json octave_json(const AnalyzeOctaveResult& r, const AnalyzeSignal& s) {
  const std::string u2 = squared_unit(s.unit);
  json j;
  j["file"] = kOctaveFile;
  j["method"] = r.method;
  j["reference_" + s.unit] = r.spectrum.reference;
  j["resolution_Hz"] = r.resolution;
  j["bands"] = r.spectrum.bands.size();
  j["f_nominal_first_Hz"] = r.spectrum.bands.front().band.nominal;
  j["f_nominal_last_Hz"] = r.spectrum.bands.back().band.nominal;
  j["overall_mean_square_" + u2] = r.spectrum.overall_mean_square;
  j["overall_level_dB"] = number(r.spectrum.overall_level);
  return j;
}

json cwt_json(const AnalyzeCwtResult& r, const AnalyzeSignal& s) {
  const std::string u2 = squared_unit(s.unit);
  const an::CwtResult& c = r.result;
  json j;
  j["files"] = cwt_files(r);
  j["wavelet"] = "morlet";
  j["omega0"] = c.omega0;
  j["power"] = "|W|^2, Torrence & Compo (1998) normalisation [" + u2 + "]";
  j["f_min_Hz"] = c.frequencies.front();
  j["f_max_Hz"] = c.frequencies.back();
  j["frequencies"] = c.n_frequencies();
  j["decimation"] = c.decimation;
  j["time_columns"] = c.n_times();
  j["padded_length"] = c.padded_length;
  j["variance_" + u2] = c.variance;
  auto peak_of = [&](const std::vector<double>& g) -> json {
    std::size_t best = g.size();
    for (std::size_t k = 0; k < g.size(); ++k)
      if (std::isfinite(g[k]) && (best == g.size() || g[k] > g[best])) best = k;
    return best == g.size() ? json(nullptr) : json(c.frequencies[best]);
  };
  j["global_peak_frequency_Hz"] = peak_of(r.global);
  j["global_outside_coi_peak_frequency_Hz"] = peak_of(r.global_outside_coi);
  if (r.at) {
    j["at_s"] = *r.at;
    j["local_time_s"] = r.local_time;
    j["local_peak_frequency_Hz"] = peak_of(r.local);
  }
  return j;
}

json lowpass_json(const AnalyzeLowpassResult& r) {
  json j;
  j["file"] = kLowpassFile;
  j["filter"] = fmt::format("Butterworth low-pass, order {}", r.order);
  j["zero_phase"] = r.zero_phase;
  return j;
}

const char* to_string(an::StaticLevelSource src) {
  switch (src) {
    case an::StaticLevelSource::given: return "given (--static)";
    case an::StaticLevelSource::window_median: return "median over --window-static";
    case an::StaticLevelSource::pre_onset_median: return "median before the onset";
  }
  return "";
}

json indicators_json(const AnalyzeIndicatorsResult& ir, const std::string& u) {
  const an::ImpactIndicators& r = ir.indicators;
  json j;
  j["static_level_" + u] = r.static_level;
  j["static_level_source"] = to_string(r.static_source);
  j["max_" + u] = r.max_value;
  j["t_max_s"] = r.t_max;
  j["min_" + u] = r.min_value;
  j["t_min_s"] = r.t_min;
  j["impact_factor"] = r.impact_factor;
  j["max_loading_pct"] = r.max_loading_pct;
  j["max_unloading_pct"] = r.max_unloading_pct;
  j["impact_detected"] = r.impact_detected;
  j["t_onset_s"] = number(r.t_onset);
  j["p1_" + u] = number(r.p1);
  j["t_p1_s"] = number(r.t_p1);
  j["p2_" + u] = number(r.p2);
  j["t_p2_s"] = number(r.t_p2);
  j["p2_cutoff_Hz"] = ir.p2_cutoff_Hz;
  j["t_forced_end_s"] = number(r.t_forced_end);
  j["t_free_end_s"] = number(r.t_free_end);
  j["contact_loss_s"] = r.contact_loss_duration;
  j["contact_loss_episodes"] = r.contact_loss_episodes;
  j["t_contact_loss_start_s"] = number(r.t_contact_loss_start);
  j["contact_loss_threshold_" + u] = ir.contact_loss_threshold;
  return j;
}

void write_cwt(const OutputFolder& folder, const AnalyzeCwtResult& cwt, const AnalyzeSignal& s) {
  const std::string u2 = squared_unit(s.unit);
  const an::CwtResult& c = cwt.result;
  {
    std::vector<std::string> header = {"t_s"};
    for (double f : c.frequencies) header.push_back(fmt::format("P_{}Hz_{}", frequency_label(f), u2));
    CsvRecorder csv(folder.file(kCwtPowerFile));
    csv.begin(header);
    std::vector<double> row(c.n_frequencies() + 1);
    for (std::size_t t = 0; t < c.n_times(); ++t) {
      row[0] = s.t0 + c.time[t];
      for (std::size_t j = 0; j < c.n_frequencies(); ++j) row[j + 1] = c.power_at(j, t);
      csv.record(row);
    }
    csv.end();
  }
  {
    CsvRecorder csv(folder.file(kCwtCoiFile));
    csv.begin({"t_s", "coi_period_s", "f_coi_Hz"});
    for (std::size_t t = 0; t < c.n_times(); ++t) csv.record({s.t0 + c.time[t], c.coi_period[t], c.coi_frequency[t]});
    csv.end();
  }
  {
    CsvRecorder csv(folder.file(kCwtGlobalFile));
    csv.begin({"f_Hz", "scale_s", "power_" + u2, "power_outside_coi_" + u2});
    for (std::size_t j = 0; j < c.n_frequencies(); ++j)
      csv.record({c.frequencies[j], c.scales[j], cwt.global[j], cwt.global_outside_coi[j]});
    csv.end();
  }
  if (cwt.at) {
    CsvRecorder csv(folder.file(kCwtLocalFile));
    csv.begin({"f_Hz", "power_" + u2});
    for (std::size_t j = 0; j < c.n_frequencies(); ++j) csv.record({c.frequencies[j], cwt.local[j]});
    csv.end();
  }
}

}  // namespace

std::vector<std::string> analyze_files(const AnalyzeResult& r) {
  std::vector<std::string> files;
  if (r.psd_file) files.push_back(kPsdFile);
  if (r.octave) files.push_back(kOctaveFile);
  if (r.cwt)
    for (const std::string& f : cwt_files(*r.cwt)) files.push_back(f);
  if (r.lowpass) files.push_back(kLowpassFile);
  return files;
}

json analyze_summary(const AnalyzeResult& r) {
  const AnalyzeSignal& s = r.signal;
  json summary;
  summary["raildyn_version"] = kVersion;
  summary["command"] = "analyze";
  summary["signal_file"] = r.signal_file;
  summary["column"] = r.column;
  summary["unit"] = s.unit;
  summary["time_source"] = s.time_source;
  summary["sample_rate_Hz"] = s.fs;
  summary["samples"] = s.x.size();
  summary["t_start_s"] = s.t0;
  summary["t_end_s"] = s.t_end();
  summary["statistics"] = statistics_json(r.statistics, s.unit);
  if (r.psd_file) summary["psd"] = psd_json(*r.psd, s);
  if (r.octave) {
    summary["octave"] = octave_json(*r.octave, s);
    if (r.octave->method == "psd") {
      json p = psd_json(*r.psd, s);
      p.erase("file");
      summary["octave"]["psd"] = p;
    }
  }
  if (r.cwt) summary["cwt"] = cwt_json(*r.cwt, s);
  if (r.lowpass) summary["lowpass_max"] = lowpass_json(*r.lowpass);
  if (r.indicators) summary["indicators"] = indicators_json(*r.indicators, s.unit);
  summary["files"] = r.files;
  summary["notes"] = r.notes;
  return summary;
}

void write_analyze(const OutputFolder& folder, const AnalyzeResult& r) {
  const AnalyzeSignal& s = r.signal;
  const std::string u2 = squared_unit(s.unit);
  if (r.psd_file) {
    const an::Psd& psd = r.psd->psd;
    CsvRecorder csv(folder.file(kPsdFile));
    csv.begin({"f_Hz", "psd_" + u2 + "_per_Hz"});
    for (std::size_t k = 0; k < psd.frequency.size(); ++k) csv.record({psd.frequency[k], psd.value[k]});
    csv.end();
  }
  if (r.octave) {
    CsvRecorder csv(folder.file(kOctaveFile));
    csv.begin({"f_centre_Hz", "f_nominal_Hz", "f_lower_Hz", "f_upper_Hz", "level_dB", "mean_square_" + u2, "bins"});
    for (const an::BandLevel& b : r.octave->spectrum.bands)
      csv.record({b.band.centre, b.band.nominal, b.band.lower, b.band.upper, b.level, b.mean_square, b.bins});
    csv.end();
  }
  if (r.cwt) write_cwt(folder, *r.cwt, s);
  if (r.lowpass) {
    CsvRecorder csv(folder.file(kLowpassFile));
    csv.begin({"f_cut_Hz", "max_" + s.unit, "t_max_s", "min_" + s.unit, "t_min_s"});
    for (const an::LowpassExtremum& e : r.lowpass->extrema) csv.record({e.cutoff_Hz, e.max, e.t_max, e.min, e.t_min});
    csv.end();
  }
  write_json(folder.file("summary.json"), analyze_summary(r));
}

}  // namespace raildyn
