#include "raildyn/io/receptance_command.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "raildyn/analysis/octave.hpp"
#include "raildyn/analysis/peaks.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/io/result_writer.hpp"
#include "raildyn/solver/decay_rate.hpp"
#include "raildyn/solver/frequency_response.hpp"

namespace raildyn {

namespace {

using json = nlohmann::ordered_json;
using Complex = std::complex<double>;

/// The FRF value of quantity q from the receptance a at ω (exact products).
Complex convert(FrfQuantity q, Complex a, double w) {
  switch (q) {
    case FrfQuantity::mobility: return Complex(0, w) * a;
    case FrfQuantity::accelerance: return -(w * w) * a;
    default: return a;
  }
}

const char* end_name(RailEnd e) {
  return e == RailEnd::clamped ? "clamped" : e == RailEnd::pinned ? "pinned" : "free";
}

/// 20 log10 |h| [dB], floored at −400 dB (a zero value, e.g. a mobility at 0 Hz).
double decibel(Complex h) {
  const double m = std::abs(h);
  return m > 0 ? std::max(20 * std::log10(m), -400.0) : -400.0;
}

/// Peaks (sign = +1) or troughs (sign = −1) of |h| in dB, located between the
/// grid points by a parabola.
json extremes(const std::vector<double>& f, const std::vector<double>& db, bool logarithmic, double prominence,
              int sign, const char* unit) {
  std::vector<double> y(db.size());
  for (std::size_t i = 0; i < db.size(); ++i) y[i] = sign * db[i];
  json list = json::array();
  for (const analysis::CurvePeak& p : analysis::find_peaks(y, prominence)) {
    const std::size_t i = p.index;
    auto x = [&](std::size_t k) { return logarithmic ? std::log(f[k]) : f[k]; };
    const analysis::Vertex v = analysis::parabola_vertex(x(i - 1), y[i - 1], x(i), y[i], x(i + 1), y[i + 1]);
    const double fv = logarithmic ? std::exp(v.x) : v.x;
    json e;
    e["f_Hz"] = fv;
    e[fmt::format("abs_{}", unit)] = std::pow(10.0, sign * v.y / 20);
    e["prominence_dB"] = p.prominence;
    e["f_grid_Hz"] = f[i];
    e[fmt::format("abs_grid_{}", unit)] = std::pow(10.0, db[i] / 20);
    list.push_back(e);
  }
  return list;
}


/// The EN 15461 decay rate (spec.decay): writes decay_rate.csv into `folder`
/// and returns the summary section.
json decay_rate_output(const LoadedTrackCase& c, const Track& track, OutputFolder& folder, int threads) {
  const DecaySpec& d = c.receptance.decay;
  const auto start = std::chrono::steady_clock::now();
  const std::vector<analysis::ThirdOctaveBand> bands = analysis::third_octave_bands(d.f_min, d.f_max);
  std::vector<FrequencyBand> edges;
  for (const auto& b : bands) edges.push_back({b.lower, b.upper});
  // The infinite track has its sleepers at x = j L: shift by the first sleeper of [track].
  const double x_inf = d.x_excitation - c.track.supports.front().position;
  // Roving hammer: a half-sine hit of T_p = 0.5 / f_top, whose spectrum stays
  // above 10 % of F(0) up to 2.6 f_top (solver/hammer_test.hpp).
  HammerOptions hammer;
  hammer.time_step = d.hammer_time_step;
  hammer.duration = d.hammer_duration;
  hammer.pulse_duration = 0.5 / edges.back().second;
  const DecayRate dr =
      d.infinite ? infinite_track_decay_rate(PeriodicTrack(periodic_cell(c.track)), x_inf, d.distances, edges,
                                             d.per_band)
      : d.roving ? roving_decay_rate(track, d.x_excitation, d.distances, edges, d.per_band, hammer, threads)
                 : track_decay_rate(track, d.x_excitation, d.distances, edges, d.per_band, threads);
  std::string text = "f_centre_Hz,f_nominal_Hz,decay_rate_dB_per_m\n";
  json rows = json::array();
  for (std::size_t b = 0; b < bands.size(); ++b) {
    fmt::format_to(std::back_inserter(text), "{:.17g},{},{:.17g}\n", bands[b].centre, analysis::nominal_label(bands[b]),
                   dr.rate[b]);
    rows.push_back({{"f_nominal_Hz", bands[b].nominal},
                    {"f_centre_Hz", bands[b].centre},
                    {"f_lower_Hz", bands[b].lower},
                    {"f_upper_Hz", bands[b].upper},
                    {"decay_rate_dB_per_m", dr.rate[b]}});
  }
  write_text_file(folder.file("decay_rate.csv"), text);
  json o;
  o["file"] = "decay_rate.csv";
  o["track"] = d.infinite ? "infinite periodic track continuing [track] (Floquet waves, docs/theory.md 7.1)"
               : d.roving ? "simulated roving-hammer test on the finite FE track of [track] (docs/theory.md 7.2)"
                          : "finite FE track of [track]";
  if (d.roving)
    o["hammer"] = {{"time_step_s", d.hammer_time_step},
                   {"duration_s", d.hammer_duration},
                   {"pulse", "half-sine"},
                   {"pulse_duration_s", hammer.pulse_duration},
                   {"hits", d.distances.size()},
                   {"sensor", "fixed at the excitation mid-span; the hammer roves over the positions"}};
  o["excitation"] = d.at;
  o["x_excitation_m"] = d.x_excitation;
  o["distances_m"] = d.distances;
  o["frequencies_per_band"] = d.per_band;
  o["bands"] = rows;
  o["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  o["definition"] =
      "EN 15461: DR = 4.343 / sum_n (<|A(x_n)|^2> / <|A(x_0)|^2> dx_n) [dB/m], <.> the mean over the band in Hz "
      "(frequencies_per_band log-centred frequencies weighted by f), dx_n half the distance between the neighbouring "
      "positions (first and last: half the distance to the one neighbour); A any FRF (only ratios enter)";
  return o;
}

const char* pad_model_name(PadModel m) { return m == PadModel::kelvin ? "kelvin" : "three_parameter"; }
const char* ballast_model_name(BallastModel m) { return m == BallastModel::kelvin ? "kelvin" : "four_parameter"; }

/// The dynamic stiffness of the pad, the ballast and the whole support of the
/// (uniform) track on the frequency grid: writes support_stiffness.csv and
/// returns the summary section (docs/input.md §8.5).
json support_stiffness_output(const TrackSpec& track, const std::vector<double>& f, OutputFolder& folder) {
  const SupportSpec& s = track.supports.front();  // [track] gives one support for every sleeper
  using Fn = Complex (*)(const SupportSpec&, double);
  const std::vector<std::pair<const char*, Fn>> parts = {
      {"pad", pad_dynamic_stiffness}, {"ballast", ballast_dynamic_stiffness}, {"support", support_dynamic_stiffness}};
  std::string text = "f_Hz";
  for (const auto& [name, fn] : parts)
    text += fmt::format(",{0}_abs_N_per_m,{0}_phase_rad,{0}_loss_factor,{0}_re_N_per_m,{0}_im_N_per_m", name);
  text += '\n';
  for (double fk : f) {
    const double w = 2 * std::numbers::pi * fk;
    fmt::format_to(std::back_inserter(text), "{:.17g}", fk);
    for (const auto& [name, fn] : parts) {
      const Complex k = fn(s, w);
      fmt::format_to(std::back_inserter(text), ",{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}", std::abs(k), std::arg(k),
                     k.imag() / k.real(), k.real(), k.imag());
    }
    text += '\n';
  }
  write_text_file(folder.file("support_stiffness.csv"), text);
  json o;
  o["file"] = "support_stiffness.csv";
  o["pad_model"] = pad_model_name(s.pad_model);
  o["ballast_model"] = ballast_model_name(s.ballast_model);
  o["pad_static_stiffness_N_per_m"] = pad_static_stiffness(s);
  o["ballast_static_stiffness_N_per_m"] = ballast_static_stiffness(s);
  o["support_static_stiffness_N_per_m"] = support_dynamic_stiffness(s, 0.0).real();
  o["definition"] =
      "dynamic stiffness k = F/dz [N/m] for a harmonic relative displacement dz exp(i omega t) of the element's two "
      "ends (docs/theory.md 1.6); pad: rail seat to sleeper; ballast: sleeper to ground (or to the ballast mass); "
      "support: rail seat to ground through pad, sleeper mass, ballast (and ballast mass on the subgrade), the rail "
      "held fixed in x, without the ballast shear coupling; phase = arg k in (-pi, pi] [rad]; loss factor = Im k / "
      "Re k";
  return o;
}

}  // namespace

const char* frf_quantity_name(FrfQuantity q) {
  switch (q) {
    case FrfQuantity::mobility: return "mobility";
    case FrfQuantity::accelerance: return "accelerance";
    default: return "receptance";
  }
}

const char* frf_quantity_unit(FrfQuantity q) {
  switch (q) {
    case FrfQuantity::mobility: return "m_per_s_per_N";
    case FrfQuantity::accelerance: return "m_per_s2_per_N";
    default: return "m_per_N";
  }
}

std::string frf_name(const ReceptanceSpec& spec, const FrfPair& p) {
  const std::string& e = spec.points.at(p.excitation).name;
  const std::string& r = spec.points.at(p.response).name;
  return p.excitation == p.response ? e : e + "_to_" + r;
}

json receptance_command(const LoadedTrackCase& c, const std::string& case_file, const std::string& out,
                        bool overwrite, int threads) {
  if (threads < 1) throw InputError(fmt::format("--threads {}: must be >= 1", threads));
  const ReceptanceSpec& spec = c.receptance;
  OutputFolder folder(out, overwrite);  // fails early if OUT exists

  const auto start = std::chrono::steady_clock::now();
  const Track track(c.track);
  const std::vector<double> f = frequencies(spec.grid);
  std::vector<double> xe, xr;  // distinct points used as excitation / response
  std::vector<int> col_e(spec.points.size(), -1), col_r(spec.points.size(), -1);
  for (const FrfPair& p : spec.pairs) {
    if (col_e[p.excitation] < 0) {
      col_e[p.excitation] = static_cast<int>(xe.size());
      xe.push_back(spec.points[p.excitation].x);
    }
    if (col_r[p.response] < 0) {
      col_r[p.response] = static_cast<int>(xr.size());
      xr.push_back(spec.points[p.response].x);
    }
  }
  std::vector<Eigen::MatrixXcd> alpha;  // per frequency, (excitation, response)
  if (spec.infinite) {
    // The infinite track has its sleepers at x = j L: shift by the first sleeper of [track].
    const PeriodicTrack infinite(periodic_cell(c.track));
    const double x0 = c.track.supports.front().position;
    std::vector<double> responses;
    for (double x : xr) responses.push_back(x - x0);
    alpha.assign(f.size(), Eigen::MatrixXcd(xe.size(), xr.size()));
    for (std::size_t e = 0; e < xe.size(); ++e) {
      const Eigen::MatrixXcd r = infinite.receptances(xe[e] - x0, responses, f);  // f × responses
      for (std::size_t k = 0; k < f.size(); ++k)
        for (std::size_t j = 0; j < xr.size(); ++j)
          alpha[k](static_cast<Eigen::Index>(e), static_cast<Eigen::Index>(j)) =
              r(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j));
    }
  } else {
    alpha = track_receptances(track, xe, xr, f, threads);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // One CSV per quantity; the summary's peaks from the same values.
  json frfs = json::array();
  for (const FrfPair& p : spec.pairs) {
    json o;
    o["name"] = frf_name(spec, p);
    o["kind"] = p.excitation == p.response ? "direct" : "transfer";
    o["excitation"] = spec.points[p.excitation].name;
    o["response"] = spec.points[p.response].name;
    o["x_excitation_m"] = spec.points[p.excitation].x;
    o["x_response_m"] = spec.points[p.response].x;
    o["peaks"] = json::object();
    o["troughs"] = json::object();
    frfs.push_back(o);
  }
  json files = json::array();
  for (FrfQuantity q : spec.quantities) {
    const char* unit = frf_quantity_unit(q);
    std::string text = "f_Hz";
    for (const FrfPair& p : spec.pairs) {
      const std::string n = frf_name(spec, p);
      text += fmt::format(",{0}_abs_{1},{0}_phase_rad,{0}_re_{1},{0}_im_{1}", n, unit);
    }
    text += '\n';
    std::vector<std::vector<double>> db(spec.pairs.size(), std::vector<double>(f.size()));
    for (std::size_t k = 0; k < f.size(); ++k) {
      const double w = 2 * std::numbers::pi * f[k];
      fmt::format_to(std::back_inserter(text), "{:.17g}", f[k]);
      for (std::size_t j = 0; j < spec.pairs.size(); ++j) {
        const FrfPair& p = spec.pairs[j];
        const Complex h = convert(q, alpha[k](col_e[p.excitation], col_r[p.response]), w);
        fmt::format_to(std::back_inserter(text), ",{:.17g},{:.17g},{:.17g},{:.17g}", std::abs(h), std::arg(h),
                       h.real(), h.imag());
        db[j][k] = decibel(h);
      }
      text += '\n';
    }
    const std::string file = fmt::format("{}.csv", frf_quantity_name(q));
    write_text_file(folder.file(file), text);
    files.push_back(file);
    for (std::size_t j = 0; j < spec.pairs.size(); ++j) {
      frfs[j]["peaks"][frf_quantity_name(q)] =
          extremes(f, db[j], spec.grid.logarithmic, spec.peak_prominence_dB, +1, unit);
      frfs[j]["troughs"][frf_quantity_name(q)] =
          extremes(f, db[j], spec.grid.logarithmic, spec.peak_prominence_dB, -1, unit);
    }
  }

  json decay;
  if (spec.decay.enabled) {
    decay = decay_rate_output(c, track, folder, threads);
    files.push_back("decay_rate.csv");
  }
  json support;
  if (spec.support_stiffness) {
    support = support_stiffness_output(c.track, f, folder);
    files.push_back("support_stiffness.csv");
  }

  double element = 0;
  for (std::size_t i = 1; i < track.nodes().size(); ++i)
    element = std::max(element, track.nodes()[i] - track.nodes()[i - 1]);

  json s;
  s["raildyn_version"] = "0.1.0";
  s["command"] = "receptance";
  s["case_file"] = case_file;
  s["title"] = c.title;
  json pts = json::array();
  for (const FrfPoint& p : spec.points) {
    json o;
    o["name"] = p.name;
    o["x_m"] = p.x;
    if (!p.at.empty()) o["at"] = p.at;
    pts.push_back(o);
  }
  s["points"] = pts;
  s["frequencies"] = {{"count", f.size()},
                      {"f_min_Hz", f.front()},
                      {"f_max_Hz", f.back()},
                      {"spacing", spec.grid.logarithmic ? "log" : "linear"}};
  s["frfs"] = frfs;
  s["files"] = files;
  s["dofs"] = track.dofs();
  s["track"] = {{"model", spec.infinite ? "infinite periodic track continuing [track] (Floquet waves, docs/theory.md "
                                         "7.1; rail = \"infinite\")"
                                       : "finite FE track (not the infinite periodic track)"},
                {"length_m", c.track.length},
                {"supports", track.supports()},
                {"pad_model", pad_model_name(c.track.supports.front().pad_model)},
                {"ballast_model", ballast_model_name(c.track.supports.front().ballast_model)},
                {"massless_dofs", track.massless_dofs()},
                {"left_end", end_name(c.track.left_end)},
                {"right_end", end_name(c.track.right_end)},
                {"rail_elements", track.elements()},
                {"longest_element_m", element},
                {"elements_per_wavelength_at_f_max", rail_bending_wavelength(c.track, f.back()) / element}};
  s["wall_s"] = wall;
  s["threads"] = threads;
  s["peak_prominence_dB"] = spec.peak_prominence_dB;
  if (spec.decay.enabled) s["decay_rate"] = decay;
  if (spec.support_stiffness) s["support_stiffness"] = support;
  s["conventions"] = {
      {"axes", "x along the rail from the left rail end [m]; displacements and forces positive downwards"},
      {"frf", "receptance alpha = w(x_response)/F(x_excitation) [m/N] for a harmonic force F exp(i omega t) on "
              "the rail; mobility = i omega alpha [m/(s N)]; accelerance = -omega^2 alpha [m/(s^2 N)]; "
              "phase = arg in (-pi, pi] [rad]"},
      {"solution", "(K + i omega C - omega^2 M) u = N(x_excitation), one sparse LU per frequency; every point is "
                   "a rail node, so values are exact nodal values of the FE model"},
      {"supports", "pad and ballast values are per rail seat (per sleeper, one rail); nothing is divided"},
      {"peaks", "local maxima (troughs: minima) of 20 log10|H| with prominence >= peak_prominence_dB, placed "
                "by a parabola through three grid points; curve ends are never peaks"}};
  s["notes"] = c.notes;
  s["input"] = c.effective;
  write_json(folder.file("summary.json"), s);
  folder.commit();
  return s;
}

}  // namespace raildyn
