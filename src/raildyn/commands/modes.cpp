#include "raildyn/commands/modes.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "raildyn/core/error.hpp"
#include "raildyn/solver/nonlinear_supports.hpp"
#include "raildyn/solver/nonreflecting_ends.hpp"

namespace raildyn {

namespace {

/// The effective complex-mode options. @throws InputError.
ComplexModeOptions checked_options(const ModeOptions& o, const ComplexModesRequest& complex) {
  if (!(o.f_min >= 0) || !std::isfinite(o.f_min)) throw InputError(fmt::format("--fmin {}: must be >= 0", o.f_min));
  if (!(o.f_max > o.f_min))
    throw InputError(fmt::format("--fmin {} Hz, --fmax {} Hz: fmax must be > fmin", o.f_min, o.f_max));
  if (o.count < 0) throw InputError(fmt::format("--count {}: must be >= 1", o.count));
  if (!std::isfinite(o.f_max) && o.count == 0) throw InputError("give --fmax or --count");
  ComplexModeOptions co = complex.options;
  if (complex.enabled) {
    if (!std::isfinite(o.f_max))
      throw InputError("--complex needs a finite --fmax (the band of the damped frequencies)");
    if (!std::isnan(co.decay_max) && !(co.decay_max > 0 && std::isfinite(co.decay_max)))
      throw InputError(fmt::format("--decay-max {}: must be > 0 [1/s]", co.decay_max));
    if (!std::isnan(co.real_max) && !(co.real_max >= 0 && std::isfinite(co.real_max)))
      throw InputError(fmt::format("--real-max {}: must be >= 0 [1/s]", co.real_max));
    co.f_min = o.f_min;
    co.f_max = o.f_max;
  } else if (complex.shapes || !std::isnan(co.decay_max) || !std::isnan(co.real_max)) {
    throw InputError("--complex-shapes, --decay-max and --real-max need --complex");
  }
  return co;
}

ComplexModesResult complex_result(const Track& track, const ComplexModeOptions& co, bool shapes) {
  const auto start = std::chrono::steady_clock::now();
  ComplexModesResult c;
  c.modes = complex_modes(track, co);
  c.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  c.f_min = co.f_min;
  c.f_max = co.f_max;
  for (const ComplexMode& m : c.modes.pairs) {
    c.damping_ratio_min = std::min(c.damping_ratio_min.value_or(HUGE_VAL), m.damping_ratio());
    c.damping_ratio_max = std::max(c.damping_ratio_max.value_or(-HUGE_VAL), m.damping_ratio());
  }
  if (shapes) {
    std::vector<const ComplexMode*> all;
    for (const ComplexMode& m : c.modes.pairs) all.push_back(&m);
    for (const ComplexMode& m : c.modes.real) all.push_back(&m);
    const std::vector<double>& nodes = track.nodes();
    const auto rows = static_cast<Eigen::Index>(nodes.size()), cols = static_cast<Eigen::Index>(all.size());
    Eigen::MatrixXd re(rows, cols), im(rows, cols);
    for (Eigen::Index j = 0; j < cols; ++j) {
      const Eigen::VectorXd phi_re = all[static_cast<std::size_t>(j)]->shape.real();
      const Eigen::VectorXd phi_im = all[static_cast<std::size_t>(j)]->shape.imag();
      for (Eigen::Index i = 0; i < rows; ++i) {
        const RailInterpolation r = track.rail_at(nodes[static_cast<std::size_t>(i)]);
        re(i, j) = track.rail_value(phi_re, r);
        im(i, j) = track.rail_value(phi_im, r);
      }
    }
    c.rail_shapes_re = std::move(re);
    c.rail_shapes_im = std::move(im);
  }
  return c;
}

}  // namespace

ModesResult compute_modes(const ModesRequest& request) {
  const ModeOptions& o = request.options;
  const ComplexModeOptions co = checked_options(o, request.complex);
  // The continuation's stiffness depends on ω: no linear eigenproblem.
  refuse_nonreflecting_ends(request.track, "raildyn modes, the eigenmodes of the finite track,");
  const auto start = std::chrono::steady_clock::now();
  const Track track(linearised_track_spec(request.track));  // tangent of the unloaded track (theory §1.9)
  const Modes modes = sparse_modes(track.mass(), track.stiffness(), o);
  ModesResult r;
  r.request = o;
  r.linearisation = linearisation_note(request.track);
  r.f = modes.frequencies();
  r.omega = modes.omega;
  for (Eigen::Index j = 0; j < modes.shapes.cols(); ++j)
    r.participation.push_back(mode_participation(track, modes.shapes.col(j)));
  r.classic = classic_resonances(r.f, r.participation);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  r.nodes = track.nodes();
  r.rail_shapes.resize(static_cast<Eigen::Index>(r.nodes.size()), modes.shapes.cols());
  for (std::size_t i = 0; i < r.nodes.size(); ++i) {
    const RailInterpolation ri = track.rail_at(r.nodes[i]);
    for (Eigen::Index j = 0; j < modes.shapes.cols(); ++j)
      r.rail_shapes(static_cast<Eigen::Index>(i), j) = track.rail_value(modes.shapes.col(j), ri);
  }
  if (request.complex.enabled) r.complex = complex_result(track, co, request.complex.shapes);
  r.dofs = track.dofs();
  r.shifts = modes.shifts;
  r.supports = track.supports();
  r.rail_elements = track.elements();
  r.length_m = request.track.length;
  r.files = modes_files(request.complex.enabled, request.complex.shapes);
  return r;
}

ModesResult modes_command(const ModesRequest& request, const CaseEcho& echo, const std::string& out, bool overwrite) {
  checked_options(request.options, request.complex);  // refuse bad options before touching OUT
  refuse_nonreflecting_ends(request.track, "raildyn modes, the eigenmodes of the finite track,");
  OutputFolder folder(out, overwrite);
  const ModesResult r = compute_modes(request);
  write_modes(folder, r, echo);
  folder.commit();
  return r;
}

}  // namespace raildyn
