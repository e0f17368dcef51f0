#include "raildyn/io/result_writer.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "raildyn/core/error.hpp"

namespace raildyn {

namespace fs = std::filesystem;

CsvRecorder::CsvRecorder(const fs::path& file) : name_(file.filename().string()) {
  f_ = std::fopen(file.c_str(), "wb");
  if (!f_) throw std::runtime_error(fmt::format("cannot create {}", file.string()));
  buf_.reserve(1 << 16);
}

CsvRecorder::~CsvRecorder() {
  if (f_) std::fclose(f_);
}

void CsvRecorder::begin(const std::vector<std::string>& channels) {
  buf_ += fmt::format("{}\n", fmt::join(channels, ","));
}

void CsvRecorder::record(const std::vector<double>& row) {
  for (std::size_t i = 0; i < row.size(); ++i) {
    if (i) buf_ += ',';
    fmt::format_to(std::back_inserter(buf_), "{:.10g}", row[i]);
  }
  buf_ += '\n';
  ++rows_;
  if (buf_.size() > (1 << 16) - 512) flush();
}

void CsvRecorder::flush() {
  if (!buf_.empty() && std::fwrite(buf_.data(), 1, buf_.size(), f_) != buf_.size())
    throw std::runtime_error(fmt::format("writing {} failed (disk full?)", name_));
  buf_.clear();
}

void CsvRecorder::end() {
  flush();
  if (std::fflush(f_) != 0) throw std::runtime_error(fmt::format("writing {} failed (disk full?)", name_));
}

OutputFolder::OutputFolder(fs::path target, bool overwrite) : target_(std::move(target)), overwrite_(overwrite) {
  if (target_.filename().empty()) target_ = target_.parent_path();  // "out/" → "out"
  std::error_code ec;
  if (fs::exists(target_, ec) && !overwrite_)
    throw InputError(fmt::format("{}: the output folder exists; choose another -o or pass --force to replace it",
                                 target_.string()));
  tmp_ = target_;
  tmp_ += fmt::format(".partial-{}", ::getpid());
  fs::remove_all(tmp_, ec);
  fs::create_directories(tmp_, ec);
  if (ec) throw InputError(fmt::format("{}: cannot create the output folder: {}", target_.string(), ec.message()));
}

OutputFolder::~OutputFolder() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(tmp_, ec);
  }
}

void OutputFolder::commit() {
  std::error_code ec;
  // An existing target (--force) is moved aside first and removed only once
  // the new folder is in place: at every moment one complete folder exists.
  fs::path old;
  if (fs::exists(target_, ec)) {
    old = target_;
    old += fmt::format(".old-{}", ::getpid());
    fs::remove_all(old, ec);
    fs::rename(target_, old, ec);
    if (ec) throw std::runtime_error(fmt::format("cannot replace {}: {}", target_.string(), ec.message()));
  }
  fs::rename(tmp_, target_, ec);
  if (ec) {
    std::error_code ignored;
    if (!old.empty()) fs::rename(old, target_, ignored);  // put the previous results back
    throw std::runtime_error(fmt::format("cannot move the results into {}: {}", target_.string(), ec.message()));
  }
  committed_ = true;
  if (!old.empty()) fs::remove_all(old, ec);
}

std::vector<std::string> run_warnings(const RunSummary& s) {
  std::vector<std::string> out;
  for (const WheelSummary& w : s.wheels)
    if (w.contact_loss > kContactLossWarning)
      out.push_back(fmt::format("wheel '{}' lost contact with the rail for {:.3g} ms in total (more than {:.3g} ms): "
                                "the contact force was 0 then and the wheel flew; the results remain valid (the "
                                "model allows contact loss), but check the irregularity depth, the speed and the "
                                "static load if this is not expected",
                                w.name, w.contact_loss * 1e3, kContactLossWarning * 1e3));
  for (const WheelSummary& w : s.wheels)
    if (w.static_force > 0 && w.max_force > kImpactFactorWarning * w.static_force)
      out.push_back(fmt::format("wheel '{}': the peak contact force {:.4g} kN at t = {:.6g} s (x = {:.6g} m) is {:.3g} "
                                "times the static load {:.4g} kN (more than {:g}): far outside the range of elastic "
                                "Hertzian contact, where the model holds; check the irregularity (depth, units) and "
                                "the speed",
                                w.name, w.max_force * 1e-3, w.time_of_max, w.x_of_max, w.impact_factor,
                                w.static_force * 1e-3, kImpactFactorWarning));
  return out;
}

nlohmann::ordered_json summary_json(const RunSummary& s, const CaseSpec& spec, const nlohmann::ordered_json& input,
                                    const std::string& case_file) {
  nlohmann::ordered_json j;
  j["raildyn_version"] = "0.1.0";
  j["case_file"] = case_file;
  j["title"] = spec.title;
  // "ok", or "interrupted" (SIGINT/SIGTERM): the data up to interrupted_at_s are complete.
  j["status"] = s.interrupted ? "interrupted" : "ok";
  if (s.interrupted) j["interrupted_at_s"] = s.interrupted_at;
  j["wheels"] = nlohmann::ordered_json::object();
  for (const WheelSummary& w : s.wheels) {
    auto& o = j["wheels"][w.name];
    o["static_contact_force_N"] = w.static_force;
    o["max_contact_force_N"] = w.max_force;
    o["min_contact_force_N"] = w.min_force;
    o["impact_factor"] = w.impact_factor;
    o["contact_loss_s"] = w.contact_loss;
    o["time_of_max_s"] = w.time_of_max;
    o["x_of_max_m"] = w.x_of_max;
  }
  j["steps"] = s.steps;
  j["dt_s"] = s.time_step;
  j["duration_s"] = s.steps * s.time_step;
  j["dofs"] = s.dofs;
  j["track_dofs"] = s.track_dofs;
  j["vehicle_dofs"] = s.vehicle_dofs;
  j["wall_s"] = s.wall_time;
  j["hertz_coefficient_N_per_m1.5"] = s.hertz_coefficient;
  j["max_contact_iterations"] = s.max_contact_iterations;
  {  // How the run was integrated ([solver] scheme, window).
    auto& o = j["solver"];
    o["scheme"] = std::string(scheme_name(spec.scheme.kind));
    if (spec.scheme.kind == Scheme::modal) {
      o["modes"] = s.modal_modes;
      o["highest_mode_Hz"] = s.modal_highest_frequency;
      o["residual_correction"] = spec.scheme.modal_residual;
    }
    o["window"] = spec.window.moving ? "moving" : "fixed";
    if (spec.window.moving) {
      o["window_shifts"] = s.window_shifts;
      o["window_roughness_points"] = s.window_roughness_points;
    }
  }
  j["conventions"] = {
      {"axes", "x along the rail from the left rail end [m]; displacements positive downwards [m]"},
      {"contact", "P = C_H max(delta, 0)^1.5, delta = z_wheel_contact - w_rail(x_wheel) - r(x_wheel) [m]"},
      {"irregularity", "r = depth of the surface below nominal (a dip or a flat is r > 0), applied as the raw "
                       "surface profile at the contact point (no wheel-radius filtering); rail irregularities at "
                       "the contact position x, wheel irregularities at the rolled distance (period 2 pi R); a "
                       "rail irregularity's contact_filter (moving average) is applied only where asked for"},
      {"supports", "pad and ballast values are per rail seat (per sleeper, one rail); nothing is divided"},
      {"static_load", "static wheel-rail contact force W, including the wheel's own weight"},
      {"track_self_weight", "not modelled; displacements are measured from the unloaded track"},
      {"time_integration", spec.scheme.kind == Scheme::generalized_alpha
                               ? fmt::format("generalized-alpha (Chung-Hulbert) spectral radius rho_inf = {}; "
                                             "contact solved at the new time level",
                                             spec.scheme.spectral_radius)
                               : fmt::format("Newmark beta = {}, gamma = {}; contact solved at the new time level",
                                             spec.time.beta, spec.time.gamma)},
  };
  if (!s.postprocess.empty()) {
    auto& pp = j["postprocess"];
    pp["skip_s"] = spec.postprocess.skip;
    for (std::size_t k = 0; k < s.postprocess.size(); ++k) {
      const WheelPostprocess& w = s.postprocess[k];
      auto& o = pp[s.wheels[k].name];
      if (w.indicators) {
        const analysis::ImpactIndicators& i = *w.indicators;
        auto num = [](double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); };
        o["indicators"] = {
            {"static_level_N", num(i.static_level)},       {"max_N", num(i.max_value)},
            {"t_max_s", num(i.t_max)},                     {"min_N", num(i.min_value)},
            {"t_min_s", num(i.t_min)},                     {"impact_factor", num(i.impact_factor)},
            {"max_loading_pct", num(i.max_loading_pct)},   {"max_unloading_pct", num(i.max_unloading_pct)},
            {"impact_detected", i.impact_detected},        {"t_onset_s", num(i.t_onset)},
            {"P1_N", num(i.p1)},                           {"t_P1_s", num(i.t_p1)},
            {"P2_N", num(i.p2)},                           {"t_P2_s", num(i.t_p2)},
            {"t_forced_end_s", num(i.t_forced_end)},       {"t_free_end_s", num(i.t_free_end)},
            {"contact_loss_s", num(i.contact_loss_duration)},
            {"contact_loss_episodes", i.contact_loss_episodes}};
      }
      if (!w.lowpass.empty()) {
        auto& l = o["lowpass_max"];
        l = nlohmann::ordered_json::array();
        for (const auto& e : w.lowpass)
          l.push_back({{"f_cut_Hz", e.cutoff_Hz}, {"max_N", e.max}, {"t_max_s", e.t_max}, {"min_N", e.min},
                       {"t_min_s", e.t_min}});
      }
      if (w.psd)
        o["psd"] = {{"file", "psd.csv"}, {"segments", w.psd->segments}, {"resolution_Hz", w.psd->resolution}};
      if (!w.wavelet.empty()) {
        // Local wavelet power spectra and their peaks (characteristic frequencies).
        auto& wl = o["wavelet"];
        wl = nlohmann::ordered_json::array();
        for (std::size_t i = 0; i < w.wavelet.size(); ++i) {
          const analysis::CharacteristicFrequencies& cf = w.wavelet[i];
          nlohmann::ordered_json peaks = nlohmann::ordered_json::array();
          for (const analysis::SpectrumPeak& p : cf.peaks)
            peaks.push_back({{"f_Hz", p.frequency}, {"power_N2", p.power}, {"prominence_dB", p.prominence_dB},
                             {"in_coi", p.in_coi}});
          const bool at_peak = i < spec.postprocess.wavelet_times.size() && std::isnan(spec.postprocess.wavelet_times[i]);
          wl.push_back({{"time_s", cf.time},
                        {"at", at_peak ? "peak" : "given"},
                        {"coi_frequency_Hz", std::isfinite(cf.coi_frequency) ? nlohmann::ordered_json(cf.coi_frequency)
                                                                             : nlohmann::ordered_json()},
                        {"dominant_f_Hz", cf.dominant < cf.peaks.size()
                                              ? nlohmann::ordered_json(cf.peaks[cf.dominant].frequency)
                                              : nlohmann::ordered_json()},
                        {"peaks", peaks},
                        {"file", "wavelet_local.csv"},
                        {"column", fmt::format("wps_F_{}_{}_N2", s.wheels[k].name, i)}});
        }
      }
    }
  }
  j["notes"] = spec.notes;
  auto warnings = spec.warnings;  // about the input, then about the run
  for (auto& w : run_warnings(s)) warnings.push_back(std::move(w));
  j["warnings"] = warnings;
  j["input"] = input;
  return j;
}

void write_postprocess_files(const OutputFolder& folder, const RunSummary& s) {
  write_postprocess_files(folder.file("psd.csv").parent_path(), s);
}

namespace {

/// wavelet_local.csv: f_Hz, then wps_F_<wheel>_<i>_N2 for every wheel and time i.
void write_wavelet_file(const fs::path& dir, const RunSummary& s) {
  const std::vector<double>* freq = nullptr;
  std::string buf = "f_Hz";
  for (std::size_t k = 0; k < s.postprocess.size(); ++k)
    for (std::size_t i = 0; i < s.postprocess[k].wavelet.size(); ++i) {
      buf += fmt::format(",wps_F_{}_{}_N2", s.wheels[k].name, i);
      freq = &s.postprocess[k].wavelet[i].frequencies;
    }
  if (!freq) return;
  buf += '\n';
  for (std::size_t j = 0; j < freq->size(); ++j) {
    fmt::format_to(std::back_inserter(buf), "{:.10g}", (*freq)[j]);
    for (const WheelPostprocess& w : s.postprocess)
      for (const auto& cf : w.wavelet) fmt::format_to(std::back_inserter(buf), ",{:.10g}", cf.power[j]);
    buf += '\n';
  }
  std::FILE* f = std::fopen((dir / "wavelet_local.csv").c_str(), "wb");
  if (!f) throw std::runtime_error("cannot create wavelet_local.csv");
  const bool ok = std::fwrite(buf.data(), 1, buf.size(), f) == buf.size();
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error("writing wavelet_local.csv failed (disk full?)");
}

}  // namespace

void write_postprocess_files(const fs::path& dir, const RunSummary& s) {
  write_wavelet_file(dir, s);
  std::vector<std::size_t> with;
  for (std::size_t k = 0; k < s.postprocess.size(); ++k)
    if (s.postprocess[k].psd) with.push_back(k);
  if (with.empty()) return;
  std::FILE* f = std::fopen((dir / "psd.csv").c_str(), "wb");
  if (!f) throw std::runtime_error("cannot create psd.csv");
  std::string buf = "f_Hz";
  for (std::size_t k : with) buf += fmt::format(",psd_F_{}_N2_per_Hz", s.wheels[k].name);
  buf += '\n';
  const auto& f0 = s.postprocess[with[0]].psd->frequency;
  for (std::size_t i = 0; i < f0.size(); ++i) {
    fmt::format_to(std::back_inserter(buf), "{:.10g}", f0[i]);
    for (std::size_t k : with) fmt::format_to(std::back_inserter(buf), ",{:.10g}", s.postprocess[k].psd->value[i]);
    buf += '\n';
  }
  const bool ok = std::fwrite(buf.data(), 1, buf.size(), f) == buf.size();
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error("writing psd.csv failed (disk full?)");
}

void write_text_file(const fs::path& file, const std::string& text) {
  std::FILE* out = std::fopen(file.c_str(), "wb");
  if (!out) throw std::runtime_error(fmt::format("cannot create {}", file.string()));
  const bool ok = std::fwrite(text.data(), 1, text.size(), out) == text.size();
  if (std::fclose(out) != 0 || !ok)
    throw std::runtime_error(fmt::format("writing {} failed (disk full?)", file.string()));
}

void write_json(const fs::path& file, const nlohmann::ordered_json& doc) {
  std::ofstream out(file, std::ios::binary);
  out << doc.dump(2) << '\n';
  if (!out) throw std::runtime_error(fmt::format("cannot write {}", file.string()));
}

}  // namespace raildyn
