#include "raildyn/io/modes_writer.hpp"
#include "raildyn/core/version.hpp"

#include <fmt/format.h>

#include <cmath>

namespace raildyn {

namespace {

using json = nlohmann::ordered_json;

constexpr const char* kModesFile = "modes.csv";
constexpr const char* kModeShapesFile = "mode_shapes.csv";
constexpr const char* kComplexModesFile = "complex_modes.csv";
constexpr const char* kComplexShapesFile = "complex_mode_shapes.csv";

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
json optional_number(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

std::vector<const ComplexMode*> all_modes(const ComplexModes& cm) {
  std::vector<const ComplexMode*> all;
  for (const ComplexMode& m : cm.pairs) all.push_back(&m);
  for (const ComplexMode& m : cm.real) all.push_back(&m);
  return all;
}

void write_modes_csv(const OutputFolder& folder, const ModesResult& r) {
  std::string text =
      "mode,f_Hz,omega_rad_per_s,rail_energy_share,sleeper_energy_share,ballast_energy_share,midspan_share,"
      "rail_sleeper_correlation\n";
  for (std::size_t j = 0; j < r.participation.size(); ++j) {
    const ModeParticipation& p = r.participation[j];
    const auto k = static_cast<Eigen::Index>(j);
    fmt::format_to(std::back_inserter(text), "{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", j + 1,
                   r.f(k), r.omega(k), p.rail_energy, p.sleeper_energy, p.ballast_energy, p.midspan_share,
                   p.rail_sleeper_correlation);
  }
  write_text_file(folder.file(kModesFile), text);
}

void write_shapes_csv(const OutputFolder& folder, const ModesResult& r) {
  std::string text = "x_m";
  for (Eigen::Index j = 0; j < r.rail_shapes.cols(); ++j) fmt::format_to(std::back_inserter(text), ",mode_{}", j + 1);
  text += '\n';
  for (std::size_t i = 0; i < r.nodes.size(); ++i) {
    fmt::format_to(std::back_inserter(text), "{:.17g}", r.nodes[i]);
    for (Eigen::Index j = 0; j < r.rail_shapes.cols(); ++j)
      fmt::format_to(std::back_inserter(text), ",{:.17g}", r.rail_shapes(static_cast<Eigen::Index>(i), j));
    text += '\n';
  }
  write_text_file(folder.file(kModeShapesFile), text);
}

void write_complex_csv(const OutputFolder& folder, const ComplexModesResult& c) {
  const std::vector<const ComplexMode*> all = all_modes(c.modes);
  std::string text =
      "mode,kind,lambda_re_per_s,lambda_im_per_s,f_natural_Hz,f_damped_Hz,damping_ratio,backward_error\n";
  for (std::size_t j = 0; j < all.size(); ++j) {
    const ComplexMode& m = *all[j];
    fmt::format_to(std::back_inserter(text), "{},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.3e}\n", j + 1,
                   m.overdamped() ? "real" : "pair", m.lambda.real(), m.lambda.imag(), m.natural_frequency(),
                   m.damped_frequency(), m.damping_ratio(), m.backward_error);
  }
  write_text_file(folder.file(kComplexModesFile), text);
}

void write_complex_shapes_csv(const OutputFolder& folder, const std::vector<double>& nodes, const Eigen::MatrixXd& re,
                              const Eigen::MatrixXd& im) {
  std::string text = "x_m";
  for (Eigen::Index j = 0; j < re.cols(); ++j)
    fmt::format_to(std::back_inserter(text), ",mode_{}_re,mode_{}_im", j + 1, j + 1);
  text += '\n';
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    fmt::format_to(std::back_inserter(text), "{:.17g}", nodes[i]);
    for (Eigen::Index j = 0; j < re.cols(); ++j)
      fmt::format_to(std::back_inserter(text), ",{:.17g},{:.17g}", re(row, j), im(row, j));
    text += '\n';
  }
  write_text_file(folder.file(kComplexShapesFile), text);
}

json complex_json(const ComplexModesResult& c) {
  const ComplexModes& cm = c.modes;
  return {{"request",
           {{"f_min_Hz", c.f_min},
            {"f_max_Hz", c.f_max},
            {"decay_max_per_s", cm.decay_max},
            {"real_max_per_s", cm.real_max}}},
          {"pairs", cm.pairs.size()},
          {"real", cm.real.size()},
          {"damping_ratio_min", optional_number(c.damping_ratio_min)},
          {"damping_ratio_max", optional_number(c.damping_ratio_max)},
          {"f_damped_max_Hz", cm.pairs.empty() ? json(nullptr) : json(cm.pairs.back().damped_frequency())},
          {"max_backward_error", cm.max_backward_error},
          {"deeper_pairs_seen", cm.deeper_pairs_seen},
          {"shift_factorisations", cm.shifts},
          {"operator_applications", cm.operator_applications},
          {"wall_s", c.wall_s}};
}

}  // namespace

std::vector<std::string> modes_files(bool complex, bool complex_shapes) {
  std::vector<std::string> files{kModesFile, kModeShapesFile};
  if (complex) files.push_back(kComplexModesFile);
  if (complex && complex_shapes) files.push_back(kComplexShapesFile);
  return files;
}

json modes_summary(const ModesResult& r, const CaseEcho& echo) {
  const ModeOptions& o = r.request;
  json list = json::array();
  for (std::size_t j = 0; j < r.participation.size(); ++j) {
    const ModeParticipation& p = r.participation[j];
    list.push_back({{"mode", j + 1},
                    {"f_Hz", r.f(static_cast<Eigen::Index>(j))},
                    {"rail_energy_share", p.rail_energy},
                    {"sleeper_energy_share", p.sleeper_energy},
                    {"ballast_energy_share", p.ballast_energy},
                    {"midspan_share", p.midspan_share},
                    {"rail_sleeper_correlation", p.rail_sleeper_correlation}});
  }
  json s;
  s["raildyn_version"] = kVersion;
  s["command"] = "modes";
  s["case_file"] = echo.case_file;
  s["title"] = echo.title;
  s["request"] = {{"f_min_Hz", o.f_min}, {"f_max_Hz", finite_or_null(o.f_max)}, {"count", o.count}};
  s["count"] = r.participation.size();
  s["dofs"] = r.dofs;
  s["shift_factorisations"] = r.shifts;
  s["track"] = {{"length_m", r.length_m}, {"supports", r.supports}, {"rail_elements", r.rail_elements}};
  if (!r.linearisation.empty()) s["linearisation"] = r.linearisation;  // a nonlinear track (theory §1.9)
  s["modes"] = list;
  json cl = json::array();
  for (const ClassicResonance& c : r.classic)
    cl.push_back({{"name", c.name}, {"mode", c.mode + 1}, {"f_Hz", c.f}, {"reason", c.reason}});
  s["classic_resonances"] = cl;
  s["complex_modes"] = r.complex ? complex_json(*r.complex) : json(nullptr);
  s["files"] = r.files;
  s["wall_s"] = r.wall_s;
  s["conventions"] = {
      {"eigenproblem",
       "K phi = omega^2 M phi of the undamped finite FE track (C ignored), phi^T M phi = 1, "
       "largest entry of phi positive; f = omega / (2 pi)"},
      {"solver",
       "Spectra shift-invert Lanczos with a sparse LDL^T of K - sigma M per shift; completeness "
       "checked by the Sylvester inertia of K - sigma M"},
      {"energy_shares", "kinetic-energy fractions phi^T M phi in rail, sleeper and ballast DOFs"},
      {"midspan_share", "sum w(mid-span)^2 / (sum w(mid-span)^2 + sum w(above sleeper)^2) of the rail"},
      {"rail_sleeper_correlation", "normalised sum of rail displacement above each sleeper times the sleeper's"},
      {"mode_shapes", "rail displacement at every rail node [m/sqrt(kg)], downwards positive"},
      {"complex_modes",
       r.complex
           ? "(lambda^2 M + lambda C + K) phi = 0 of the damped track (docs/theory.md 9.1): pairs with "
             "2 pi f_min <= Im lambda <= 2 pi f_max and -Re lambda <= decay_max (one member, Im lambda > 0, listed; "
             "its conjugate is implied), over-damped real modes with 2 pi f_min <= |lambda| <= real_max; "
             "phi^T (2 lambda M + C) phi = 1; f_natural = |lambda|/(2 pi), f_damped = Im lambda/(2 pi), "
             "damping_ratio = -Re lambda/|lambda|; shift-invert Krylov-Schur, complete in the region"
           : "not computed (use --complex)"}};
  s["notes"] = echo.notes;
  s["input"] = echo.effective;
  return s;
}

void write_modes(const OutputFolder& folder, const ModesResult& r, const CaseEcho& echo) {
  write_modes_csv(folder, r);
  write_shapes_csv(folder, r);
  if (r.complex) {
    write_complex_csv(folder, *r.complex);
    if (r.complex->rail_shapes_re)
      write_complex_shapes_csv(folder, r.nodes, *r.complex->rail_shapes_re, *r.complex->rail_shapes_im);
  }
  write_json(folder.file("summary.json"), modes_summary(r, echo));
}

}  // namespace raildyn
