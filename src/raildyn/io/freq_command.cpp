#include "raildyn/io/freq_command.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "raildyn/analysis/peaks.hpp"
#include "raildyn/contact/hertz.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/io/result_writer.hpp"
#include "raildyn/solver/periodic_track.hpp"
#include "raildyn/vehicle/vehicle.hpp"

namespace raildyn {

namespace {

using json = nlohmann::ordered_json;
using Complex = std::complex<double>;

double decibel(double m) { return m > 0 ? std::max(20 * std::log10(m), -400.0) : -400.0; }

/// Peaks (sign +1) or troughs (−1) of the curve y (dB) with prominence ≥ p,
/// located between grid points by a parabola (in log f on a log grid).
json extremes(const std::vector<double>& f, const std::vector<double>& db, bool logarithmic, double p, int sign,
              double scale, const char* unit) {
  std::vector<double> y(db.size());
  for (std::size_t i = 0; i < db.size(); ++i) y[i] = sign * db[i];
  json list = json::array();
  for (const analysis::CurvePeak& pk : analysis::find_peaks(y, p)) {
    const std::size_t i = pk.index;
    auto x = [&](std::size_t k) { return logarithmic ? std::log(f[k]) : f[k]; };
    const analysis::Vertex v = analysis::parabola_vertex(x(i - 1), y[i - 1], x(i), y[i], x(i + 1), y[i + 1]);
    json e;
    e["f_Hz"] = logarithmic ? std::exp(v.x) : v.x;
    e[fmt::format("abs_{}", unit)] = scale * std::pow(10.0, sign * v.y / 20);
    e["prominence_dB"] = pk.prominence;
    list.push_back(e);
  }
  return list;
}

Vehicle assembled(const CaseSpec& c) {
  return c.vehicle.half_car ? assemble_half_car(*c.vehicle.half_car) : assemble_vehicle(c.vehicle);
}

}  // namespace

WheelReceptance freq_wheel_receptance(const CaseSpec& c) {
  Vehicle v;
  try {
    v = assembled(c);
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("[vehicle]: {}", e.what()));
  }
  if (v.wheels.size() != c.vehicle.wheels.size())
    throw std::logic_error("raildyn freq: the assembled vehicle has another number of wheels");
  return [v = std::move(v)](double omega) {
    try {
      return wheel_receptance(v, omega);
    } catch (const std::invalid_argument& e) {
      throw NumericalError(e.what());
    }
  };
}

json freq_command(const LoadedFreqCase& c, const std::string& case_file, const std::string& out, bool overwrite,
                  int threads) {
  if (threads < 1) throw InputError(fmt::format("--threads {}: must be >= 1", threads));
  OutputFolder folder(out, overwrite);  // fails early if OUT exists
  const auto start = std::chrono::steady_clock::now();
  const CaseSpec& cs = c.spec;
  const FreqSpec& fs = c.freq;
  const std::vector<WheelSpec>& wheels = cs.vehicle.wheels;
  const std::size_t n = wheels.size();

  MovingIrregularitySpec spec;
  spec.x = freq_wheel_positions(c);
  spec.speed = cs.vehicle.speed;
  spec.rail = fs.rail;
  for (const WheelSpec& w : wheels) spec.hertz_stiffness.push_back(hertz_linear_stiffness(cs.contact.coefficient, w.static_load));
  const std::vector<double> f = frequencies(fs.grid);
  const MovingIrregularityResult r = moving_irregularity(cs.track, spec, freq_wheel_receptance(cs), f, threads);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // contact_force.csv
  std::string text = "f_Hz";
  for (const WheelSpec& w : wheels)
    text += fmt::format(
        ",{0}_abs_N_per_m,{0}_phase_rad,{0}_re_N_per_m,{0}_im_N_per_m,{0}_N,{0}_single_abs_N_per_m,"
        "{0}_single_phase_rad,{0}_single_N,{0}_ratio_dB",
        w.name);
  text += '\n';
  std::vector<std::vector<double>> db(n, std::vector<double>(f.size())), db_single = db, ratio = db;
  for (std::size_t k = 0; k < f.size(); ++k) {
    fmt::format_to(std::back_inserter(text), "{:.17g}", f[k]);
    for (std::size_t j = 0; j < n; ++j) {
      const Complex p = r.own(k, static_cast<int>(j)), s = r.single[k][static_cast<Eigen::Index>(j)];
      ratio[j][k] = decibel(std::abs(p)) - decibel(std::abs(s));
      fmt::format_to(std::back_inserter(text), ",{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}",
                     std::abs(p), std::arg(p), p.real(), p.imag(), std::abs(p) * fs.roughness, std::abs(s),
                     std::arg(s), std::abs(s) * fs.roughness, ratio[j][k]);
      db[j][k] = decibel(std::abs(p));
      db_single[j][k] = decibel(std::abs(s));
    }
    text += '\n';
  }
  write_text_file(folder.file("contact_force.csv"), text);

  // rail_receptance.csv
  text = "f_Hz";
  for (const WheelSpec& a : wheels)
    for (const WheelSpec& b : wheels)
      text += fmt::format(",G_{0}_{1}_abs_m_per_N,G_{0}_{1}_phase_rad,G_{0}_{1}_re_m_per_N,G_{0}_{1}_im_m_per_N", a.name,
                          b.name);
  text += '\n';
  for (std::size_t k = 0; k < f.size(); ++k) {
    fmt::format_to(std::back_inserter(text), "{:.17g}", f[k]);
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = 0; b < n; ++b) {
        const Complex g = r.rail[k](static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
        fmt::format_to(std::back_inserter(text), ",{:.17g},{:.17g},{:.17g},{:.17g}", std::abs(g), std::arg(g), g.real(),
                       g.imag());
      }
    text += '\n';
  }
  write_text_file(folder.file("rail_receptance.csv"), text);

  // summary.json
  const TrackSpec& tr = cs.track;
  json ws = json::array();
  for (std::size_t j = 0; j < n; ++j) {
    const double x = spec.x[j];
    // Place relative to the sleepers (the nearest one; the periodic track continues them).
    double nearest = tr.supports.front().position, best = std::abs(x - nearest);
    for (const SupportSpec& s : tr.supports)
      if (std::abs(x - s.position) < best) {
        best = std::abs(x - s.position);
        nearest = s.position;
      }
    if (fs.rail == RailRepresentation::infinite) {
      const PeriodicCell cell = periodic_cell(tr);
      const double rel = x - tr.supports.front().position;
      nearest = tr.supports.front().position + std::round(rel / cell.spacing) * cell.spacing;
    }
    json o;
    o["name"] = wheels[j].name;
    o["x_m"] = x;
    o["offset_m"] = wheels[j].offset;
    o["from_nearest_sleeper_m"] = x - nearest;
    o["static_load_N"] = wheels[j].static_load;
    o["hertz_stiffness_N_per_m"] = spec.hertz_stiffness[j];
    o["delay_s"] = r.delay[j];
    o["peaks"] = extremes(f, db[j], fs.grid.logarithmic, fs.peak_prominence_dB, +1, 1.0, "N_per_m");
    o["troughs"] = extremes(f, db[j], fs.grid.logarithmic, fs.peak_prominence_dB, -1, 1.0, "N_per_m");
    o["single_peaks"] = extremes(f, db_single[j], fs.grid.logarithmic, fs.peak_prominence_dB, +1, 1.0, "N_per_m");
    o["single_troughs"] = extremes(f, db_single[j], fs.grid.logarithmic, fs.peak_prominence_dB, -1, 1.0, "N_per_m");
    if (n > 1) {
      // The coupling peaks: maxima of |ΔP_j/ΔP_j,single| in dB (prominence ≥ 0.1 dB).
      std::vector<double> fp;
      for (const analysis::CurvePeak& pk : analysis::find_peaks(ratio[j], 0.1)) fp.push_back(f[pk.index]);
      std::vector<double> gaps;
      for (std::size_t i = 1; i < fp.size(); ++i) gaps.push_back(fp[i] - fp[i - 1]);
      json cp;
      cp["count"] = fp.size();
      if (!gaps.empty()) {
        std::nth_element(gaps.begin(), gaps.begin() + static_cast<std::ptrdiff_t>(gaps.size() / 2), gaps.end());
        cp["median_spacing_Hz"] = gaps[gaps.size() / 2];
      }
      double a = 0;  // the nearest other wheel
      for (std::size_t k = 0; k < n; ++k)
        if (k != j && (a == 0 || std::abs(spec.x[k] - x) < a)) a = std::abs(spec.x[k] - x);
      if (a > 0) cp["V_over_a_Hz"] = cs.vehicle.speed / a;
      cp["definition"] = "local maxima of 20 log10 |dP_j / dP_j,single| with prominence >= 0.1 dB over the grid; "
                         "a = distance to the nearest other wheel";
      o["coupling_peaks"] = cp;
    }
    ws.push_back(o);
  }

  json s;
  s["raildyn_version"] = "0.1.0";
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
    const PeriodicCell cell = periodic_cell(tr);
    s["rail"] = {{"model", "infinite periodic track continuing [track] (Floquet waves, docs/theory.md 7.1)"},
                 {"spacing_m", cell.spacing},
                 {"elements_per_bay", cell.elements_per_bay}};
  } else {
    s["rail"] = {{"model", "finite FE track of [track] (its ends reflect waves)"},
                 {"length_m", tr.length},
                 {"supports", tr.supports.size()},
                 {"elements_per_bay", tr.elements_per_bay}};
  }
  s["files"] = {"contact_force.csv", "rail_receptance.csv"};
  s["wall_s"] = wall;
  s["threads"] = threads;
  s["peak_prominence_dB"] = fs.peak_prominence_dB;
  s["conventions"] = {
      {"axes", "x along the rail [m]; displacements and forces positive downwards; roughness r > 0 = material "
               "missing (a dip), opening the contact"},
      {"model", "moving irregularity: wheels fixed at x_j, roughness drawn under them at speed V; wheel j sees "
                "r_j = r_1 exp(-i omega (x_1 - x_j)/V); dP = -(G_w + G_r + diag(1/k_H))^-1 r, k_H = 1.5 C_H^(2/3) "
                "P0^(1/3); harmonic time dependence exp(i omega t)"},
      {"contact_force", "<w>_abs/phase/re/im: dP_j / r_j [N/m], the dynamic contact force of wheel j per unit "
                        "roughness under wheel j itself; <w>_N = |dP_j| for the roughness amplitude roughness_m; "
                        "<w>_single_*: wheel j alone on the rail; <w>_ratio_dB = 20 log10 |dP_j / dP_j,single|"},
      {"rail_receptance", "G_<a>_<b>: rail displacement at wheel a per unit force at wheel b [m/N]"}};
  s["notes"] = c.notes;
  s["input"] = c.effective;
  write_json(folder.file("summary.json"), s);
  folder.commit();
  return s;
}

}  // namespace raildyn
