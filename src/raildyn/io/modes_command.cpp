#include "raildyn/io/modes_command.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "raildyn/core/error.hpp"
#include "raildyn/io/result_writer.hpp"

namespace raildyn {

namespace {

using json = nlohmann::ordered_json;

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace

json modes_command(const TrackSpec& spec, const ModeOptions& o, const ComplexModesRequest& complex,
                   const std::string& title, const std::string& case_file,
                   const json& effective, const std::vector<std::string>& notes, const std::string& out,
                   bool overwrite) {
  if (!(o.f_min >= 0) || !std::isfinite(o.f_min)) throw InputError(fmt::format("--fmin {}: must be >= 0", o.f_min));
  if (!(o.f_max > o.f_min))
    throw InputError(fmt::format("--fmin {} Hz, --fmax {} Hz: fmax must be > fmin", o.f_min, o.f_max));
  if (o.count < 0) throw InputError(fmt::format("--count {}: must be >= 1", o.count));
  if (!std::isfinite(o.f_max) && o.count == 0) throw InputError("give --fmax or --count");
  ComplexModeOptions co = complex.options;
  if (complex.enabled) {
    if (!std::isfinite(o.f_max)) throw InputError("--complex needs a finite --fmax (the band of the damped frequencies)");
    if (!std::isnan(co.decay_max) && !(co.decay_max > 0 && std::isfinite(co.decay_max)))
      throw InputError(fmt::format("--decay-max {}: must be > 0 [1/s]", co.decay_max));
    if (!std::isnan(co.real_max) && !(co.real_max >= 0 && std::isfinite(co.real_max)))
      throw InputError(fmt::format("--real-max {}: must be >= 0 [1/s]", co.real_max));
    co.f_min = o.f_min;
    co.f_max = o.f_max;
  } else if (complex.shapes || !std::isnan(co.decay_max) || !std::isnan(co.real_max)) {
    throw InputError("--complex-shapes, --decay-max and --real-max need --complex");
  }
  OutputFolder folder(out, overwrite);

  const auto start = std::chrono::steady_clock::now();
  const Track track(spec);
  const Modes modes = sparse_modes(track.mass(), track.stiffness(), o);
  const Eigen::VectorXd f = modes.frequencies();
  std::vector<ModeParticipation> part;
  for (Eigen::Index j = 0; j < modes.shapes.cols(); ++j) part.push_back(mode_participation(track, modes.shapes.col(j)));
  const std::vector<ClassicResonance> classic = classic_resonances(f, part);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::string text =
      "mode,f_Hz,omega_rad_per_s,rail_energy_share,sleeper_energy_share,ballast_energy_share,midspan_share,"
      "rail_sleeper_correlation\n";
  json list = json::array();
  for (std::size_t j = 0; j < part.size(); ++j) {
    const ModeParticipation& p = part[j];
    const auto k = static_cast<Eigen::Index>(j);
    fmt::format_to(std::back_inserter(text), "{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", j + 1,
                   f(k), modes.omega(k), p.rail_energy, p.sleeper_energy, p.ballast_energy, p.midspan_share,
                   p.rail_sleeper_correlation);
    list.push_back({{"mode", j + 1},
                    {"f_Hz", f(k)},
                    {"rail_energy_share", p.rail_energy},
                    {"sleeper_energy_share", p.sleeper_energy},
                    {"ballast_energy_share", p.ballast_energy},
                    {"midspan_share", p.midspan_share},
                    {"rail_sleeper_correlation", p.rail_sleeper_correlation}});
  }
  write_text_file(folder.file("modes.csv"), text);

  text = "x_m";
  for (std::size_t j = 0; j < part.size(); ++j) fmt::format_to(std::back_inserter(text), ",mode_{}", j + 1);
  text += '\n';
  for (double x : track.nodes()) {
    const RailInterpolation r = track.rail_at(x);
    fmt::format_to(std::back_inserter(text), "{:.17g}", x);
    for (Eigen::Index j = 0; j < modes.shapes.cols(); ++j)
      fmt::format_to(std::back_inserter(text), ",{:.17g}", track.rail_value(modes.shapes.col(j), r));
    text += '\n';
  }
  write_text_file(folder.file("mode_shapes.csv"), text);

  json complex_summary = nullptr;
  std::vector<std::string> files{"modes.csv", "mode_shapes.csv"};
  if (complex.enabled) {
    const auto c_start = std::chrono::steady_clock::now();
    const ComplexModes cm = complex_modes(track, co);
    const double c_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - c_start).count();
    std::vector<const ComplexMode*> all;
    for (const ComplexMode& m : cm.pairs) all.push_back(&m);
    for (const ComplexMode& m : cm.real) all.push_back(&m);
    text = "mode,kind,lambda_re_per_s,lambda_im_per_s,f_natural_Hz,f_damped_Hz,damping_ratio,backward_error\n";
    double zmin = HUGE_VAL, zmax = -HUGE_VAL;
    for (std::size_t j = 0; j < all.size(); ++j) {
      const ComplexMode& m = *all[j];
      fmt::format_to(std::back_inserter(text), "{},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.3e}\n", j + 1,
                     m.overdamped() ? "real" : "pair", m.lambda.real(), m.lambda.imag(), m.natural_frequency(),
                     m.damped_frequency(), m.damping_ratio(), m.backward_error);
      if (!m.overdamped()) {
        zmin = std::min(zmin, m.damping_ratio());
        zmax = std::max(zmax, m.damping_ratio());
      }
    }
    write_text_file(folder.file("complex_modes.csv"), text);
    files.push_back("complex_modes.csv");
    if (complex.shapes) {
      text = "x_m";
      for (std::size_t j = 0; j < all.size(); ++j)
        fmt::format_to(std::back_inserter(text), ",mode_{}_re,mode_{}_im", j + 1, j + 1);
      text += '\n';
      std::vector<Eigen::VectorXd> re, im;
      for (const ComplexMode* m : all) {
        re.push_back(m->shape.real());
        im.push_back(m->shape.imag());
      }
      for (double x : track.nodes()) {
        const RailInterpolation r = track.rail_at(x);
        fmt::format_to(std::back_inserter(text), "{:.17g}", x);
        for (std::size_t j = 0; j < all.size(); ++j)
          fmt::format_to(std::back_inserter(text), ",{:.17g},{:.17g}", track.rail_value(re[j], r),
                         track.rail_value(im[j], r));
        text += '\n';
      }
      write_text_file(folder.file("complex_mode_shapes.csv"), text);
      files.push_back("complex_mode_shapes.csv");
    }
    complex_summary = {{"request",
                        {{"f_min_Hz", co.f_min},
                         {"f_max_Hz", co.f_max},
                         {"decay_max_per_s", cm.decay_max},
                         {"real_max_per_s", cm.real_max}}},
                       {"pairs", cm.pairs.size()},
                       {"real", cm.real.size()},
                       {"damping_ratio_min", all.empty() || cm.pairs.empty() ? json(nullptr) : json(zmin)},
                       {"damping_ratio_max", all.empty() || cm.pairs.empty() ? json(nullptr) : json(zmax)},
                       {"f_damped_max_Hz", cm.pairs.empty() ? json(nullptr) : json(cm.pairs.back().damped_frequency())},
                       {"max_backward_error", cm.max_backward_error},
                       {"deeper_pairs_seen", cm.deeper_pairs_seen},
                       {"shift_factorisations", cm.shifts},
                       {"operator_applications", cm.operator_applications},
                       {"wall_s", c_wall}};
  }

  json s;
  s["raildyn_version"] = "0.1.0";
  s["command"] = "modes";
  s["case_file"] = case_file;
  s["title"] = title;
  s["request"] = {{"f_min_Hz", o.f_min}, {"f_max_Hz", finite_or_null(o.f_max)}, {"count", o.count}};
  s["count"] = part.size();
  s["dofs"] = track.dofs();
  s["shift_factorisations"] = modes.shifts;
  s["track"] = {{"length_m", spec.length}, {"supports", track.supports()}, {"rail_elements", track.elements()}};
  s["modes"] = list;
  json cl = json::array();
  for (const ClassicResonance& c : classic)
    cl.push_back({{"name", c.name}, {"mode", c.mode + 1}, {"f_Hz", c.f}, {"reason", c.reason}});
  s["classic_resonances"] = cl;
  s["complex_modes"] = complex_summary;
  s["files"] = files;
  s["wall_s"] = wall;
  s["conventions"] = {
      {"eigenproblem", "K phi = omega^2 M phi of the undamped finite FE track (C ignored), phi^T M phi = 1, "
                       "largest entry of phi positive; f = omega / (2 pi)"},
      {"solver", "Spectra shift-invert Lanczos with a sparse LDL^T of K - sigma M per shift; completeness "
                 "checked by the Sylvester inertia of K - sigma M"},
      {"energy_shares", "kinetic-energy fractions phi^T M phi in rail, sleeper and ballast DOFs"},
      {"midspan_share", "sum w(mid-span)^2 / (sum w(mid-span)^2 + sum w(above sleeper)^2) of the rail"},
      {"rail_sleeper_correlation", "normalised sum of rail displacement above each sleeper times the sleeper's"},
      {"mode_shapes", "rail displacement at every rail node [m/sqrt(kg)], downwards positive"},
      {"complex_modes",
       complex.enabled
           ? "(lambda^2 M + lambda C + K) phi = 0 of the damped track (docs/theory.md 9.1): pairs with "
             "2 pi f_min <= Im lambda <= 2 pi f_max and -Re lambda <= decay_max (one member, Im lambda > 0, listed; "
             "its conjugate is implied), over-damped real modes with 2 pi f_min <= |lambda| <= real_max; "
             "phi^T (2 lambda M + C) phi = 1; f_natural = |lambda|/(2 pi), f_damped = Im lambda/(2 pi), "
             "damping_ratio = -Re lambda/|lambda|; shift-invert Krylov-Schur, complete in the region"
           : "not computed (use --complex)"}};
  s["notes"] = notes;
  s["input"] = effective;
  write_json(folder.file("summary.json"), s);
  folder.commit();
  return s;
}

}  // namespace raildyn
