#include "raildyn/io/freq_writer.hpp"
#include "raildyn/core/version.hpp"

#include <fmt/format.h>

#include <cmath>

namespace raildyn {

namespace {

using json = nlohmann::ordered_json;
using Complex = std::complex<double>;

constexpr const char* kContactForceFile = "contact_force.csv";
constexpr const char* kRailReceptanceFile = "rail_receptance.csv";

json extremes_json(const std::vector<analysis::SpectrumExtremum>& list) {
  json a = json::array();
  for (const analysis::SpectrumExtremum& e : list) {
    json o;
    o["f_Hz"] = e.f;
    o["abs_N_per_m"] = e.magnitude;
    o["prominence_dB"] = e.prominence_dB;
    a.push_back(o);
  }
  return a;
}

void write_contact_force(const OutputFolder& folder, const LoadedFreqCase& c, const FreqResult& r) {
  const std::vector<WheelSpec>& wheels = c.spec.vehicle.wheels;
  const double roughness = c.freq.roughness;
  std::string text = "f_Hz";
  for (const WheelSpec& w : wheels)
    text += fmt::format(
        ",{0}_abs_N_per_m,{0}_phase_rad,{0}_re_N_per_m,{0}_im_N_per_m,{0}_N,{0}_single_abs_N_per_m,"
        "{0}_single_phase_rad,{0}_single_N,{0}_ratio_dB",
        w.name);
  text += '\n';
  const std::vector<double>& f = r.model.f;
  for (std::size_t k = 0; k < f.size(); ++k) {
    fmt::format_to(std::back_inserter(text), "{:.17g}", f[k]);
    for (std::size_t j = 0; j < wheels.size(); ++j) {
      const Complex p = r.model.own(k, static_cast<int>(j)), s = r.model.single[k][static_cast<Eigen::Index>(j)];
      fmt::format_to(std::back_inserter(text),
                     ",{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}", std::abs(p),
                     std::arg(p), p.real(), p.imag(), std::abs(p) * roughness, std::abs(s), std::arg(s),
                     std::abs(s) * roughness, r.wheels[j].ratio_dB[k]);
    }
    text += '\n';
  }
  write_text_file(folder.file(kContactForceFile), text);
}

void write_rail_receptance(const OutputFolder& folder, const LoadedFreqCase& c, const FreqResult& r) {
  const std::vector<WheelSpec>& wheels = c.spec.vehicle.wheels;
  const std::size_t n = wheels.size();
  std::string text = "f_Hz";
  for (const WheelSpec& a : wheels)
    for (const WheelSpec& b : wheels)
      text += fmt::format(",G_{0}_{1}_abs_m_per_N,G_{0}_{1}_phase_rad,G_{0}_{1}_re_m_per_N,G_{0}_{1}_im_m_per_N",
                          a.name, b.name);
  text += '\n';
  const std::vector<double>& f = r.model.f;
  for (std::size_t k = 0; k < f.size(); ++k) {
    fmt::format_to(std::back_inserter(text), "{:.17g}", f[k]);
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = 0; b < n; ++b) {
        const Complex g = r.model.rail[k](static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
        fmt::format_to(std::back_inserter(text), ",{:.17g},{:.17g},{:.17g},{:.17g}", std::abs(g), std::arg(g), g.real(),
                       g.imag());
      }
    text += '\n';
  }
  write_text_file(folder.file(kRailReceptanceFile), text);
}

}  // namespace

std::vector<std::string> freq_files() { return {kContactForceFile, kRailReceptanceFile}; }

json freq_summary(const LoadedFreqCase& c, const std::string& case_file, const FreqResult& r) {
  const CaseSpec& cs = c.spec;
  const FreqSpec& fs = c.freq;
  const std::vector<WheelSpec>& wheels = cs.vehicle.wheels;
  const std::vector<double>& f = r.model.f;
  json ws = json::array();
  for (std::size_t j = 0; j < wheels.size(); ++j) {
    const FreqWheelResult& w = r.wheels[j];
    json o;
    o["name"] = wheels[j].name;
    o["x_m"] = w.x_m;
    o["offset_m"] = wheels[j].offset;
    o["from_nearest_sleeper_m"] = w.from_nearest_sleeper_m;
    o["static_load_N"] = wheels[j].static_load;
    o["hertz_stiffness_N_per_m"] = w.hertz_stiffness;
    o["delay_s"] = r.model.delay[j];
    o["peaks"] = extremes_json(w.peaks);
    o["troughs"] = extremes_json(w.troughs);
    o["single_peaks"] = extremes_json(w.single_peaks);
    o["single_troughs"] = extremes_json(w.single_troughs);
    if (w.coupling) {
      json cp;
      cp["count"] = w.coupling->count;
      if (w.coupling->median_spacing_Hz) cp["median_spacing_Hz"] = *w.coupling->median_spacing_Hz;
      if (w.coupling->V_over_a_Hz) cp["V_over_a_Hz"] = *w.coupling->V_over_a_Hz;
      cp["definition"] =
          "local maxima of 20 log10 |dP_j / dP_j,single| with prominence >= 0.1 dB over the grid; "
          "a = distance to the nearest other wheel";
      o["coupling_peaks"] = cp;
    }
    ws.push_back(o);
  }

  const TrackSpec& tr = cs.track;
  json s;
  s["raildyn_version"] = kVersion;
  s["command"] = "freq";
  s["case_file"] = case_file;
  s["title"] = c.title;
  s["wheels"] = ws;
  s["speed_m_per_s"] = cs.vehicle.speed;
  s["hertz_coefficient_N_per_m1.5"] = cs.contact.coefficient;
  s["roughness_m"] = fs.roughness;
  s["leading_wheel_at"] = fs.at;
  s["frequencies"] = {{"count", f.size()},
                      {"f_min_Hz", f.front()},
                      {"f_max_Hz", f.back()},
                      {"spacing", fs.grid.logarithmic ? "log" : "linear"}};
  if (fs.rail == RailRepresentation::infinite) {
    s["rail"] = {{"model", "infinite periodic track continuing [track] (Floquet waves, docs/theory.md 7.1)"},
                 {"spacing_m", r.spacing_m},
                 {"elements_per_bay", r.elements_per_bay}};
  } else {
    s["rail"] = {{"model", "finite FE track of [track] (its ends reflect waves)"},
                 {"length_m", tr.length},
                 {"supports", tr.supports.size()},
                 {"elements_per_bay", tr.elements_per_bay}};
  }
  if (!r.linearisation.empty()) s["linearisation"] = r.linearisation;  // a nonlinear track (theory §1.9)
  s["files"] = r.files;
  s["wall_s"] = r.wall_s;
  s["threads"] = r.threads;
  s["peak_prominence_dB"] = fs.peak_prominence_dB;
  s["conventions"] = {
      {"axes",
       "x along the rail [m]; displacements and forces positive downwards; roughness r > 0 = material "
       "missing (a dip), opening the contact"},
      {"model",
       "moving irregularity: wheels fixed at x_j, roughness drawn under them at speed V; wheel j sees "
       "r_j = r_1 exp(-i omega (x_1 - x_j)/V); dP = -(G_w + G_r + diag(1/k_H))^-1 r, k_H = 1.5 C_H^(2/3) "
       "P0^(1/3); harmonic time dependence exp(i omega t)"},
      {"contact_force",
       "<w>_abs/phase/re/im: dP_j / r_j [N/m], the dynamic contact force of wheel j per unit "
       "roughness under wheel j itself; <w>_N = |dP_j| for the roughness amplitude roughness_m; "
       "<w>_single_*: wheel j alone on the rail; <w>_ratio_dB = 20 log10 |dP_j / dP_j,single|"},
      {"rail_receptance", "G_<a>_<b>: rail displacement at wheel a per unit force at wheel b [m/N]"}};
  if (r.noise) s["noise"] = noise_summary(*cs.noise, *r.noise);
  s["notes"] = c.notes;
  s["input"] = c.effective;
  return s;
}

void write_freq(const OutputFolder& folder, const LoadedFreqCase& c, const std::string& case_file,
                const FreqResult& r) {
  write_contact_force(folder, c, r);
  write_rail_receptance(folder, c, r);
  if (r.noise) write_noise(folder, *c.spec.noise, *r.noise);
  write_json(folder.file("summary.json"), freq_summary(c, case_file, r));
}

}  // namespace raildyn
