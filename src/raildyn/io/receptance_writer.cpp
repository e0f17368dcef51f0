#include "raildyn/io/receptance_writer.hpp"
#include "raildyn/core/version.hpp"

#include <fmt/format.h>

#include <cmath>

namespace raildyn {

namespace {

using json = nlohmann::ordered_json;
using Complex = std::complex<double>;

const char* end_name(RailEnd e) { return e == RailEnd::clamped ? "clamped" : e == RailEnd::pinned ? "pinned" : "free"; }
std::string pad_model_name(PadModel m) { return std::string(name_of(m)); }
const char* ballast_model_name(BallastModel m) { return m == BallastModel::kelvin ? "kelvin" : "four_parameter"; }

constexpr const char* kDecayRateFile = "decay_rate.csv";
constexpr const char* kSupportStiffnessFile = "support_stiffness.csv";
/// The parts of support_stiffness.csv, in SupportStiffnessResult::k order.
constexpr std::array<const char*, 3> kSupportParts = {"pad", "ballast", "support"};

std::string frf_file(FrfQuantity q) { return fmt::format("{}.csv", frf_quantity_name(q)); }

json extremes_json(const std::vector<FrfExtremum>& list, const char* unit) {
  json a = json::array();
  for (const FrfExtremum& x : list) {
    const analysis::SpectrumExtremum& e = x.at;
    json o;
    o["f_Hz"] = e.f;
    o[fmt::format("abs_{}", unit)] = e.magnitude;
    o["prominence_dB"] = e.prominence_dB;
    o["f_grid_Hz"] = e.f_grid;
    o[fmt::format("abs_grid_{}", unit)] = e.grid_magnitude;
    if (x.kind) o["kind"] = frf_peak_kind_name(*x.kind);
    a.push_back(o);
  }
  return a;
}

void write_frf_csv(const OutputFolder& folder, const ReceptanceSpec& spec, const ReceptanceResult& r, std::size_t q) {
  const char* unit = frf_quantity_unit(spec.quantities[q]);
  std::string text = "f_Hz";
  for (const FrfCurve& c : r.frfs)
    text += fmt::format(",{0}_abs_{1},{0}_phase_rad,{0}_re_{1},{0}_im_{1}", frf_name(spec, c.pair), unit);
  text += '\n';
  for (std::size_t k = 0; k < r.f.size(); ++k) {
    fmt::format_to(std::back_inserter(text), "{:.17g}", r.f[k]);
    for (const FrfCurve& c : r.frfs) {
      const Complex h = c.values[q][k];
      fmt::format_to(std::back_inserter(text), ",{:.17g},{:.17g},{:.17g},{:.17g}", std::abs(h), std::arg(h), h.real(),
                     h.imag());
    }
    text += '\n';
  }
  write_text_file(folder.file(frf_file(spec.quantities[q])), text);
}

/// One rail: decay_rate_dB_per_m; two rails: one column per rail, named by its side.
void write_decay_csv(const OutputFolder& folder, const DecayRateResult& d) {
  const bool two = !d.rate_right.empty();
  std::string text = two ? "f_centre_Hz,f_nominal_Hz,decay_rate_left_dB_per_m,decay_rate_right_dB_per_m\n"
                         : "f_centre_Hz,f_nominal_Hz,decay_rate_dB_per_m\n";
  for (std::size_t b = 0; b < d.bands.size(); ++b) {
    fmt::format_to(std::back_inserter(text), "{:.17g},{},{:.17g}", d.bands[b].centre,
                   analysis::nominal_label(d.bands[b]), d.rate[b]);
    if (two) fmt::format_to(std::back_inserter(text), ",{:.17g}", d.rate_right[b]);
    text += '\n';
  }
  write_text_file(folder.file(kDecayRateFile), text);
}

json decay_json(const DecaySpec& d, const DecayRateResult& r) {
  json rows = json::array();
  const bool two = !r.rate_right.empty();
  for (std::size_t b = 0; b < r.bands.size(); ++b) {
    json row = {{"f_nominal_Hz", r.bands[b].nominal},
                {"f_centre_Hz", r.bands[b].centre},
                {"f_lower_Hz", r.bands[b].lower},
                {"f_upper_Hz", r.bands[b].upper}};
    if (two) {
      row["decay_rate_left_dB_per_m"] = r.rate[b];
      row["decay_rate_right_dB_per_m"] = r.rate_right[b];
    } else {
      row["decay_rate_dB_per_m"] = r.rate[b];
    }
    rows.push_back(std::move(row));
  }
  json o;
  o["file"] = kDecayRateFile;
  o["track"] = d.infinite ? "infinite periodic track continuing [track] (Floquet waves, docs/theory.md 7.1)"
               : d.roving ? "simulated roving-hammer test on the finite FE track of [track] (docs/theory.md 7.2)"
                          : "finite FE track of [track]";
  if (d.roving)
    o["hammer"] = {{"time_step_s", d.hammer_time_step},
                   {"duration_s", d.hammer_duration},
                   {"pulse", "half-sine"},
                   {"pulse_duration_s", r.pulse_duration_s},
                   {"hits", d.distances.size()},
                   {"sensor", "fixed at the excitation mid-span; the hammer roves over the positions"}};
  o["excitation"] = d.at;
  o["x_excitation_m"] = d.x_excitation;
  o["distances_m"] = d.distances;
  o["frequencies_per_band"] = d.per_band;
  o["bands"] = rows;
  o["wall_s"] = r.wall_s;
  o["definition"] =
      "EN 15461: DR = 4.343 / sum_n (<|A(x_n)|^2> / <|A(x_0)|^2> dx_n) [dB/m], <.> the mean over the band in Hz "
      "(frequencies_per_band log-centred frequencies weighted by f), dx_n half the distance between the neighbouring "
      "positions (first and last: half the distance to the one neighbour); A any FRF (only ratios enter)";
  return o;
}

void write_support_csv(const OutputFolder& folder, const std::vector<double>& f, const SupportStiffnessResult& s) {
  std::string text = "f_Hz";
  for (const char* name : kSupportParts)
    text += fmt::format(",{0}_abs_N_per_m,{0}_phase_rad,{0}_loss_factor,{0}_re_N_per_m,{0}_im_N_per_m", name);
  text += '\n';
  for (std::size_t i = 0; i < f.size(); ++i) {
    fmt::format_to(std::back_inserter(text), "{:.17g}", f[i]);
    for (const Complex& k : s.k[i])
      fmt::format_to(std::back_inserter(text), ",{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}", std::abs(k), std::arg(k),
                     k.imag() / k.real(), k.real(), k.imag());
    text += '\n';
  }
  write_text_file(folder.file(kSupportStiffnessFile), text);
}

json support_json(const SupportSpec& s, const SupportStiffnessResult& r) {
  json o;
  o["file"] = kSupportStiffnessFile;
  o["pad_model"] = pad_model_name(s.pad_model);
  o["ballast_model"] = ballast_model_name(s.ballast_model);
  o["pad_static_stiffness_N_per_m"] = r.pad_static;
  o["ballast_static_stiffness_N_per_m"] = r.ballast_static;
  o["support_static_stiffness_N_per_m"] = r.support_static;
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

const char* frf_peak_kind_name(FrfPeakKind k) {
  return k == FrfPeakKind::standing_wave ? "standing_wave" : "resonance";
}

std::vector<std::string> receptance_files(const ReceptanceSpec& spec) {
  std::vector<std::string> files;
  for (FrfQuantity q : spec.quantities) files.push_back(frf_file(q));
  if (spec.decay.enabled) files.push_back(kDecayRateFile);
  if (spec.support_stiffness) files.push_back(kSupportStiffnessFile);
  return files;
}

json receptance_summary(const LoadedTrackCase& c, const std::string& case_file, const ReceptanceResult& r) {
  const ReceptanceSpec& spec = c.receptance;
  json frfs = json::array();
  for (const FrfCurve& curve : r.frfs) {
    const FrfPair& p = curve.pair;
    json o;
    o["name"] = frf_name(spec, p);
    o["kind"] = p.excitation == p.response ? "direct" : "transfer";
    o["excitation"] = spec.points[p.excitation].name;
    o["response"] = spec.points[p.response].name;
    o["x_excitation_m"] = spec.points[p.excitation].x;
    o["x_response_m"] = spec.points[p.response].x;
    o["peaks"] = json::object();
    o["troughs"] = json::object();
    for (std::size_t q = 0; q < spec.quantities.size(); ++q) {
      const char* unit = frf_quantity_unit(spec.quantities[q]);
      o["peaks"][frf_quantity_name(spec.quantities[q])] = extremes_json(curve.peaks[q], unit);
      o["troughs"][frf_quantity_name(spec.quantities[q])] = extremes_json(curve.troughs[q], unit);
    }
    frfs.push_back(o);
  }

  json s;
  s["raildyn_version"] = kVersion;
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
  s["frequencies"] = {{"count", r.f.size()},
                      {"f_min_Hz", r.f.front()},
                      {"f_max_Hz", r.f.back()},
                      {"spacing", spec.grid.logarithmic ? "log" : "linear"}};
  s["frfs"] = frfs;
  if (!r.linearisation.empty()) s["linearisation"] = r.linearisation;  // a nonlinear track (theory §1.9)
  s["files"] = r.files;
  s["dofs"] = r.dofs;
  const bool nonreflecting = !c.track.nonreflecting_ends.empty();
  s["track"] = {{"model", spec.infinite   ? "infinite periodic track continuing [track] (Floquet waves, docs/theory.md "
                                            "7.1; rail = \"infinite\")"
                          : nonreflecting ? "finite FE track with non-reflecting ends (the semi-infinite periodic "
                                            "track of each end bay beyond it, docs/theory.md 7.4)"
                                          : "finite FE track (not the infinite periodic track)"},
                {"length_m", c.track.length},
                {"supports", r.supports},
                {"pad_model", pad_model_name(c.track.supports.front().pad_model)},
                {"ballast_model", ballast_model_name(c.track.supports.front().ballast_model)},
                {"massless_dofs", r.massless_dofs},
                {"left_end", nonreflecting ? "nonreflecting" : end_name(c.track.left_end)},
                {"right_end", nonreflecting ? "nonreflecting" : end_name(c.track.right_end)},
                {"rail_elements", r.rail_elements},
                {"longest_element_m", r.longest_element_m},
                {"elements_per_wavelength_at_f_max", r.elements_per_wavelength_at_f_max}};
  s["wall_s"] = r.wall_s;
  s["threads"] = r.threads;
  s["peak_prominence_dB"] = spec.peak_prominence_dB;
  if (r.decay_rate) s["decay_rate"] = decay_json(spec.decay, *r.decay_rate);
  if (r.support_stiffness) s["support_stiffness"] = support_json(c.track.supports.front(), *r.support_stiffness);
  s["conventions"] = {
      {"axes", "x along the rail from the left rail end [m]; displacements and forces positive downwards"},
      {"frf",
       "receptance alpha = w(x_response)/F(x_excitation) [m/N] for a harmonic force F exp(i omega t) on "
       "the rail; mobility = i omega alpha [m/(s N)]; accelerance = -omega^2 alpha [m/(s^2 N)]; "
       "phase = arg in (-pi, pi] [rad]"},
      {"solution",
       "(K + i omega C - omega^2 M) u = N(x_excitation), one sparse LU per frequency; every point is "
       "a rail node, so values are exact nodal values of the FE model"},
      {"supports", "pad and ballast values are per rail seat (per sleeper, one rail); nothing is divided"},
      {"peaks",
       "local maxima (troughs: minima) of 20 log10|H| with prominence >= peak_prominence_dB, placed "
       "by a parabola through three grid points; curve ends are never peaks"}};
  if (r.peaks_classified)
    s["conventions"]["peak_kind"] = fmt::format(
        "finite track: a peak is a resonance if the same FRF of the infinite periodic track continuing [track] has "
        "a peak (prominence >= {:g} dB) within {:g} % in frequency (each such peak claims the nearest one), "
        "otherwise a standing wave between the rail ends (docs/theory.md 9.2)",
        r.reference_prominence_dB, 100 * r.peak_match_window);
  s["notes"] = c.notes;
  s["input"] = c.effective;
  return s;
}

void write_receptance(const OutputFolder& folder, const LoadedTrackCase& c, const std::string& case_file,
                      const ReceptanceResult& r) {
  for (std::size_t q = 0; q < c.receptance.quantities.size(); ++q) write_frf_csv(folder, c.receptance, r, q);
  if (r.decay_rate) write_decay_csv(folder, *r.decay_rate);
  if (r.support_stiffness) write_support_csv(folder, r.f, *r.support_stiffness);
  write_json(folder.file("summary.json"), receptance_summary(c, case_file, r));
}

}  // namespace raildyn
