#include "raildyn/io/calibrate_writer.hpp"

#include <fmt/format.h>

#include <cmath>

#include "raildyn/io/receptance_writer.hpp"

namespace raildyn {

namespace {

using json = nlohmann::ordered_json;

constexpr const char* kCalibrationFile = "calibration.json";
constexpr const char* kFitFile = "fit.csv";
constexpr const char* kFittedFile = "fitted.toml";

/// A number for JSON: NaN and ±inf as null (JSON has no such numbers).
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string level_unit(const CalibrateData& d) {
  if (d.kind == CalibrateDataKind::decay_rate) return "dB/m";
  switch (d.quantity) {
    case FrfQuantity::mobility: return "dB re 1 m/(s N)";
    case FrfQuantity::accelerance: return "dB re 1 m/(s2 N)";
    default: return "dB re 1 m/N";
  }
}

double level(const CalibrateData& d, double v) {
  return d.kind == CalibrateDataKind::decay_rate ? v : 20 * std::log10(v);
}

std::string g17(double v) { return fmt::format("{:.17g}", v); }

}  // namespace

std::vector<std::string> calibrate_files() { return {kCalibrationFile, kFitFile, kFittedFile}; }

json calibration_json(const LoadedCalibrateCase& c, const std::string& case_file, const CalibrateResult& r) {
  const CalibrateSpec& spec = c.calibrate;
  json doc;
  doc["raildyn"] = "calibrate";
  doc["case"] = case_file;
  doc["title"] = c.base.title;
  doc["model"] = spec.infinite ? "infinite periodic track" : "finite track";
  doc["residual"] = name_of(spec.residual);
  json params = json::array();
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    const CalibrateParameter& q = spec.parameters[i];
    const CalibratedParameter& p = r.parameters[i];
    params.push_back({{"key", q.key},
                      {"unit", q.unit},
                      {"value", p.value},
                      {"sigma_log", number(p.log_sigma)},
                      {"interval_1sigma", {number(p.low), number(p.high)}},
                      {"start", q.start},
                      {"bounds", {q.lower, q.upper}},
                      {"at_bound", p.at_bound}});
  }
  doc["parameters"] = params;
  json corr = json::array();
  for (Eigen::Index i = 0; i < r.fit.correlation.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < r.fit.correlation.cols(); ++j) row.push_back(number(r.fit.correlation(i, j)));
    corr.push_back(row);
  }
  doc["correlation"] = corr;
  doc["correlation_limit"] = spec.correlation_limit;
  json pairs = json::array();
  for (const CorrelatedPair& p : r.correlated)
    pairs.push_back(
        {{"parameters",
          {spec.parameters[static_cast<std::size_t>(p.i)].key, spec.parameters[static_cast<std::size_t>(p.j)].key}},
         {"rho", number(p.rho)},
         {"hint", p.hint}});
  doc["correlated_pairs"] = pairs;
  doc["rank_deficient"] = r.fit.rank_deficient;
  json data = json::array();
  for (std::size_t s = 0; s < spec.data.size(); ++s) {
    const CalibrateData& d = spec.data[s];
    const CalibratedData& o = r.data[s];
    json e{{"name", d.name}, {"file", d.file}, {"kind", d.kind == CalibrateDataKind::frf ? "frf" : "decay_rate"}};
    if (d.kind == CalibrateDataKind::frf) {
      e["quantity"] = frf_quantity_name(d.quantity);
      e["excitation"] = c.base.receptance.points[static_cast<std::size_t>(d.excitation)].name;
      e["response"] = c.base.receptance.points[static_cast<std::size_t>(d.response)].name;
    }
    e["band_Hz"] = {d.band_min, d.band_max};
    e["points"] = d.f.size();
    e["rms_dB"] = o.rms_dB;
    json bands = json::array();
    for (const BandResidual& b : o.bands)
      bands.push_back({{"nominal_Hz", b.nominal_Hz}, {"points", b.count}, {"rms_dB", b.rms_dB}, {"misfit", b.misfit}});
    e["rms_dB_per_band"] = bands;
    e["runs_test_z"] = o.runs_z;
    e["systematic_residuals"] = o.systematic;
    data.push_back(e);
  }
  doc["data"] = data;
  json starts = json::array();
  for (const LeastSquaresStart& s : r.fit.starts)
    starts.push_back({{"start", s.start},
                      {"end", s.end},
                      {"cost", number(s.cost)},
                      {"iterations", s.iterations},
                      {"converged", s.converged},
                      {"best", s.best}});
  doc["fit"] = {{"cost", r.fit.cost},
                {"residuals", r.residual_count},
                {"residual_rms", r.residual_rms},
                {"residual_variance", r.fit.residual_variance},
                {"starts", r.fit.starts.size()},
                {"starts_at_best", r.fit.starts_at_best},
                {"evaluations", r.fit.evaluations},
                {"wall_s", r.wall_s}};
  doc["starts"] = starts;
  doc["set"] = r.set;
  doc["warnings"] = r.warnings;
  doc["notes"] = c.notes;
  doc["conventions"] = {
      {"parameters", "fitted as ln p inside [lower, upper] (Levenberg-Marquardt, Ceres Solver)"},
      {"sigma_log", "standard deviation of ln p from the Gauss-Newton covariance s^2 (J^T J)^-1, s^2 = sum r^2/(m-n)"},
      {"interval_1sigma", "[p exp(-sigma_log), p exp(sigma_log)]"},
      {"residual_dB", "FRF: 20 log10(|H_fit| / |H_meas|); decay rate: 20 log10(DR_fit / DR_meas)"},
      {"runs_test_z", "Wald-Wolfowitz runs test of the residual signs; below -3: systematic residuals"}};
  doc["input"] = c.effective;
  return doc;
}

std::string fit_csv(const LoadedCalibrateCase& c, const CalibrateResult& r) {
  std::string text =
      "dataset,f_Hz,measured_level,fitted_level,level_unit,residual_dB,measured_phase_rad,fitted_phase_rad,weight\n";
  for (std::size_t s = 0; s < c.calibrate.data.size(); ++s) {
    const CalibrateData& d = c.calibrate.data[s];
    const CalibratedData& o = r.data[s];
    const std::string unit = level_unit(d);
    for (std::size_t k = 0; k < d.f.size(); ++k) {
      const bool phase = d.kind == CalibrateDataKind::frf && !d.phase.empty();
      text += fmt::format("{},{},{},{},{},{},{},{},{}\n", d.name, g17(d.f[k]), g17(level(d, d.magnitude[k])),
                          g17(level(d, o.fitted[k])), unit, g17(o.residual_dB[k]), phase ? g17(d.phase[k]) : "",
                          phase ? g17(o.fitted_phase[k]) : "", g17(d.weight[k]));
    }
  }
  return text;
}

void write_calibration(const OutputFolder& folder, const LoadedCalibrateCase& c, const std::string& case_file,
                       const CalibrateResult& r) {
  write_json(folder.file(kCalibrationFile), calibration_json(c, case_file, r));
  write_text_file(folder.file(kFitFile), fit_csv(c, r));
  write_text_file(folder.file(kFittedFile), r.fitted_toml);
}

}  // namespace raildyn
