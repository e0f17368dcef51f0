#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <numbers>
#include <limits>
#include <cmath>
#include <stdexcept>

#include "raildyn/core/error.hpp"
#include "raildyn/core/interrupt.hpp"
#include "raildyn/excitation/contact_filter.hpp"
#include "raildyn/excitation/corrugation.hpp"
#include "raildyn/excitation/profile.hpp"
#include "raildyn/simulation/case.hpp"
#include "raildyn/simulation/window.hpp"
#include "raildyn/solver/modal_solver.hpp"
#include "raildyn/solver/static_equilibrium.hpp"

namespace raildyn {

namespace {

double resolve_hertz(const ContactSpec& c) {
  if (c.coefficient > 0) return c.coefficient;
  if (c.zhai_wheel_radius > 0) return zhai_hertz_coefficient(c.zhai_wheel_radius);
  return hertz_coefficient(c.geometry, c.wheel_material, c.rail_material);
}

struct ProbeChannel {
  ProbeQuantity quantity;
  bool rail;
  RailInterpolation at;  // rail
  int dof = -1;          // sleeper/ballast
};

const char* suffix(ProbeQuantity q) {
  switch (q) {
    case ProbeQuantity::displacement: return "u_m";
    case ProbeQuantity::velocity: return "v_m_per_s";
    case ProbeQuantity::acceleration: return "a_m_per_s2";
  }
  return "";
}

// --- Irregularities (docs/theory.md §3) -------------------------------------

/// Contact-filter length b_j [m] of each wheel (0: no filter).
std::vector<double> filter_lengths(const ContactFilterSpec& f, const CaseSpec& spec) {
  const std::size_t nw = spec.vehicle.wheels.size();
  switch (f.kind) {
    case ContactFilterSpec::Kind::none: return std::vector<double>(nw, 0.0);
    case ContactFilterSpec::Kind::length: return std::vector<double>(nw, f.length);
    case ContactFilterSpec::Kind::hertz: {
      std::vector<double> b(nw);
      for (std::size_t j = 0; j < nw; ++j) {
        try {
          b[j] = hertz_contact_length(spec.contact.geometry, spec.contact.wheel_material, spec.contact.rail_material,
                                      spec.vehicle.wheels[j].static_load);
        } catch (const std::invalid_argument& e) {
          throw InputError(fmt::format("contact filter over the Hertz contact length needs the contact geometry: {}",
                                       e.what()));
        }
      }
      return b;
    }
  }
  return std::vector<double>(nw, 0.0);
}

/// Adds a rail irregularity built by make(b) for filter lengths b_j: one shared
/// object if all wheels have the same b, else one per wheel (rail_per_wheel).
template <class Make>
void add_rail(CoupledModel& m, const std::vector<double>& b, Make make) {
  if (std::adjacent_find(b.begin(), b.end(), std::not_equal_to<>()) == b.end()) {
    m.excitation.rail.push_back(make(b.empty() ? 0.0 : b.front()));
    return;
  }
  m.excitation.rail_per_wheel.resize(m.wheels());
  for (int j = 0; j < m.wheels(); ++j) m.excitation.rail_per_wheel[j].push_back(make(b[j]));
}

/// The contact filter (if b > 0) of an integrable rail irregularity.
std::shared_ptr<const Irregularity> filtered(std::shared_ptr<const Irregularity> r, double b) {
  if (b > 0) return std::make_shared<MovingAverage>(std::move(r), b);
  return r;
}

void add_irregularities(const CaseSpec& spec, CoupledModel& m) {
  m.excitation.wheel.resize(m.wheels());
  // The stretch of rail the wheels visit during the run (roughness grid).
  const double travelled = spec.vehicle.speed * static_cast<double>(step_count(spec)) * spec.newmark.time_step;
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo;
  for (int j = 0; j < m.wheels(); ++j) {
    x_lo = std::min(x_lo, m.global_x(j, 0.0));
    x_hi = std::max(x_hi, m.global_x(j, 0.0) + travelled);
  }
  for (const IrregularitySpec& irr : spec.irregularities) {
    std::visit(
        [&](const auto& s) {
          using T = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<T, CosineDipSpec>) {
            add_rail(m, filter_lengths(s.filter, spec), [&](double b) {
              return filtered(std::make_shared<CosineDip>(s.depth, s.length, s.start), b);
            });
          } else if constexpr (std::is_same_v<T, WheelFlatSpec>) {
            // Phase: the rolled distance s = x − x_j(0) at which the leading edge meets the rail at `start`.
            const double phase = s.start - m.wheel_x(s.wheel, 0.0);
            auto flat = s.shape == WheelFlatShape::chordal ? WheelFlat::chordal(s.length, s.radius, phase)
                                                           : WheelFlat::rounded(s.length, s.depth, s.radius, phase);
            m.excitation.wheel.at(s.wheel).push_back(std::make_shared<WheelFlat>(flat));
          } else if constexpr (std::is_same_v<T, CorrugationSpec>) {
            add_rail(m, filter_lengths(s.filter, spec), [&](double b) {
              return filtered(std::make_shared<Corrugation>(s.wavelength, s.amplitude, s.start, s.end, s.taper), b);
            });
          } else if constexpr (std::is_same_v<T, RoughnessSpec>) {
            const auto components = roughness_components(
                roughness_band_levels(s.spectrum, s.offset, s.wavelength_min, s.wavelength_max), s.per_band, s.seed);
            add_rail(m, filter_lengths(s.filter, spec), [&](double b) -> std::shared_ptr<const Irregularity> {
              const std::string label = fmt::format("({}, seed {})", s.source, s.seed);
              // Moving window: tabulated chunk by chunk as the wheels go (memory
              // independent of the distance); `end` may be unbounded there.
              if (spec.window.moving)
                return std::make_shared<SlidingRoughness>(components, s.start,
                                                          std::min(s.end, std::max(x_hi, s.start) + 1.0), b, label);
              return std::make_shared<Roughness>(components, s.start, s.end, x_lo - 0.01, x_hi + 0.01, b, label);
            });
          } else if constexpr (std::is_same_v<T, ProfileSpec>) {
            add_rail(m, filter_lengths(s.filter, spec), [&](double b) {
              return filtered(std::make_shared<MeasuredProfile>(s.x, s.depth, s.file), b);
            });
          }
        },
        irr);
  }
}

/// First rail position x ≥ x0 at which wheel `j` (at x0 at t = 0) meets the
/// irregularity (the impact onset for the indicators); nullopt if it does not
/// begin ahead of the wheel (e.g. roughness under it from the start).
std::optional<double> onset_position(const IrregularitySpec& irr, int j, double x0) {
  auto ahead = [&](double x) { return x >= x0 ? std::optional<double>(x) : std::nullopt; };
  return std::visit(
      [&](const auto& s) -> std::optional<double> {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, WheelFlatSpec>) {
          if (s.wheel != j) return std::nullopt;
          const double c = 2 * std::numbers::pi * s.radius;
          return s.start + std::ceil((x0 - s.start) / c) * c;  // first contact of the leading edge at x ≥ x0
        } else if constexpr (std::is_same_v<T, ProfileSpec>) {
          return ahead(s.x.front());
        } else {
          return ahead(s.start);
        }
      },
      irr);
}

}  // namespace

CoupledModel assemble(const CaseSpec& spec) {
  // A rail probe gets a mesh node at its x, so that it reads the exact nodal
  // value (the local deflection of a loaded element vanishes at nodes).
  TrackSpec track = spec.track;
  for (const ProbeSpec& p : spec.output.probes)
    if (p.target == ProbeTarget::rail) track.extra_nodes.push_back(p.x);
  CoupledModel m{Track(track), assemble_vehicle(spec.vehicle), {}, {}, spec.vehicle.speed, spec.vehicle.position};
  add_irregularities(spec, m);
  m.hertz_coefficient.assign(m.wheels(), resolve_hertz(spec.contact));
  return m;
}

namespace {

/// The analyses asked for in spec.postprocess, on each wheel's force history
/// starting at step `first`; `lead` holds the steps before `first` (kept only
/// for the low-pass maxima, whose filter needs a lead-in: else its start-up
/// edge can set the maximum at the first analysed sample).
std::vector<WheelPostprocess> postprocess(const CaseSpec& spec, const RunSummary& sum,
                                          const std::vector<std::vector<double>>& force,
                                          const std::vector<std::vector<double>>& lead, long first) {
  const PostprocessSpec& pp = spec.postprocess;
  const double fs = 1.0 / spec.newmark.time_step, t0 = static_cast<double>(first) * spec.newmark.time_step;
  std::vector<WheelPostprocess> out(force.size());
  for (std::size_t j = 0; j < force.size(); ++j) {
    const std::vector<double>& f = force[j];
    if (f.size() < 16)
      throw InputError(fmt::format("postprocess: only {} samples after postprocess.skip; run longer or skip less",
                                   f.size()));
    if (pp.indicators) {
      analysis::ImpactOptions o;
      o.t0 = t0;
      o.static_level = sum.wheels[j].static_force;
      // The onset is known: when the wheel reaches the first irregularity ahead
      // of it (automatic detection would take another wheel's disturbance,
      // felt through the rail, for this wheel's impact).
      const double x0 = spec.vehicle.position + spec.vehicle.wheels[j].offset;
      const double t_end = t0 + static_cast<double>(f.size() - 1) / fs;
      double onset = std::numeric_limits<double>::infinity();
      for (const IrregularitySpec& irr : spec.irregularities)
        if (const auto x = onset_position(irr, static_cast<int>(j), x0))
          onset = std::min(onset, (*x - x0) / spec.vehicle.speed);
      if (onset >= t0 && onset < t_end) o.onset_time = onset;
      out[j].indicators = analysis::impact_indicators(f, fs, o);
    }
    if (!pp.lowpass_cutoffs.empty()) {
      analysis::LowpassExtremaOptions o;
      o.order = pp.lowpass_order;
      // Filter the whole record from t = 0; the extremes after the skip.
      std::vector<double> whole = j < lead.size() ? lead[j] : std::vector<double>();
      o.first = whole.size();
      o.t0 = t0 - static_cast<double>(whole.size()) / fs;
      whole.insert(whole.end(), f.begin(), f.end());
      out[j].lowpass = analysis::lowpass_extrema(whole, fs, pp.lowpass_cutoffs, o);
    }
    if (pp.psd) {
      analysis::WelchOptions o;
      o.window = pp.psd_window;
      o.overlap_fraction = pp.psd_overlap;
      std::size_t seg = 2;
      if (pp.psd_segment > 0) {
        seg = static_cast<std::size_t>(std::lround(pp.psd_segment * fs));
      } else {
        while (seg * 2 <= f.size() / 4) seg *= 2;
      }
      if (seg < 2 || seg > f.size())
        throw InputError(fmt::format("postprocess.psd_segment = {} s: must lie between 2 time steps and the "
                                     "analysed duration {} s",
                                     pp.psd_segment, static_cast<double>(f.size()) / fs));
      o.segment_length = seg;
      out[j].psd = analysis::welch_psd(f, fs, o);
    }
    if (pp.wavelet) {
      // Local wavelet power spectra (analysis/wavelet_peaks.hpp) at the asked
      // times; NaN = the time of this wheel's largest force in the analysed record.
      std::vector<double> at;
      for (double t : pp.wavelet_times) {
        if (std::isnan(t)) {
          const auto imax = std::max_element(f.begin(), f.end()) - f.begin();
          at.push_back(static_cast<double>(imax) / fs);
        } else {
          at.push_back(std::clamp(t - t0, 0.0, static_cast<double>(f.size() - 1) / fs));
        }
      }
      analysis::CwtOptions co;
      co.omega0 = pp.wavelet_omega0;
      analysis::SpectrumPeakOptions po;
      po.min_prominence_dB = pp.wavelet_prominence;
      const std::vector<double> freq =
          analysis::log_spaced_frequencies(pp.wavelet_f_min, pp.wavelet_f_max, static_cast<std::size_t>(pp.wavelet_count));
      out[j].wavelet = analysis::characteristic_frequencies(f, fs, freq, at, co, po);
      for (auto& r : out[j].wavelet) r.time += t0;  // on the run's time axis
    }
  }
  return out;
}

/// The time integrator of a run (spec.scheme): direct Newmark, or the track
/// by complex modal superposition (ModalSolver). The modal solver computes
/// only the track DOFs that the probes read (and those under the wheels).
class Integrator {
 public:
  Integrator(const CoupledModel& model, const CaseSpec& spec) {
    if (spec.scheme.kind == SchemeSpec::Kind::newmark) {
      newmark_.emplace(model, spec.newmark);
      return;
    }
    ModalSettings ms;
    ms.newmark = spec.newmark;
    ms.cutoff = spec.scheme.modal_cutoff;
    ms.count = spec.scheme.modal_count;
    ms.residual = spec.scheme.modal_residual;
    modal_.emplace(model, ms);
    std::vector<int> dofs;
    for (const ProbeSpec& p : spec.output.probes) {
      if (p.target == ProbeTarget::rail) {
        for (int d : model.track.rail_at(p.x).dofs)
          if (d >= 0) dofs.push_back(d);
      } else {
        const int k = model.track.nearest_support(p.x);
        const int d = p.target == ProbeTarget::sleeper ? model.track.sleeper_dof(k) : model.track.ballast_dof(k);
        if (d >= 0) dofs.push_back(d);
      }
    }
    if (dofs.empty()) dofs.push_back(0);  // (an empty list would mean every DOF)
    modal_->set_output_dofs(std::move(dofs));
  }
  void start(const CoupledState& s) { newmark_ ? newmark_->start(s) : modal_->start(s); }
  void step() { newmark_ ? newmark_->step() : modal_->step(); }
  const CoupledState& state() const { return newmark_ ? newmark_->state() : modal_->state(); }
  const std::vector<RailInterpolation>& wheel_points() const {
    return newmark_ ? newmark_->wheel_points() : modal_->wheel_points();
  }
  int contact_iterations() const { return newmark_ ? newmark_->contact_iterations() : modal_->contact_iterations(); }
  /// The modal scheme's kept modes (0 for Newmark) and their highest natural frequency [Hz].
  int modes() const { return modal_ ? static_cast<int>(modal_->modes().size()) : 0; }
  double highest_mode_frequency() const {
    double f = 0;
    if (modal_)
      for (const ComplexMode& m : modal_->modes()) f = std::max(f, m.natural_frequency());
    return f;
  }

 private:
  std::optional<NewmarkSolver> newmark_;
  std::optional<ModalSolver> modal_;
};

/// The message of a numerical failure in time step n: the step, the time, the
/// offending quantity and what to change (docs/errors.md).
std::string step_failure(const std::string& what, long n, long steps, const CaseSpec& spec, const CoupledModel& model,
                         const CoupledState& s) {
  const double dt = spec.newmark.time_step;
  std::string quantity, advice;
  for (int j = 0; j < model.wheels() && quantity.empty(); ++j)
    if (j < static_cast<int>(s.force.size()) && !std::isfinite(s.force[j]))
      quantity = fmt::format("; contact force of wheel '{}' = {} N", model.vehicle.wheels[j].name, s.force[j]);
  if (quantity.empty() && !s.vehicle_u.allFinite()) quantity = "; a vehicle displacement is not finite";
  // The modal scheme leaves the track entries it does not compute as NaN by
  // design (ModalSolver::state()), so only the direct scheme's track state says
  // something; a modal failure shows in the forces or the vehicle.
  if (quantity.empty() && spec.scheme.kind == SchemeSpec::Kind::newmark && !s.track_u.allFinite())
    quantity = "; a track displacement is not finite";
  if (what.find("Newton") != std::string::npos)
    advice = fmt::format("the wheel-rail compression changed too much in one step: halve solver.time_step "
                         "(now {:.3g} s), or check the irregularity depth and the contact stiffness",
                         dt);
  else
    advice = fmt::format("check the input for extreme values (stiffness, mass, damping, irregularity depth); with "
                         "very stiff elements a smaller solver.time_step (now {:.3g} s) helps, and solver.beta = 0.25, "
                         "gamma = 0.5 (the default) is unconditionally stable",
                         dt);
  return fmt::format("step {} of {} (t = {:.6g} s): {}{}; {}", n, steps, static_cast<double>(n) * dt, what, quantity,
                     advice);
}

}  // namespace

long step_count(const CaseSpec& spec) {
  return static_cast<long>(std::ceil(spec.duration / spec.newmark.time_step - 1e-9));
}

RunSummary run(const CaseSpec& spec, Recorder* recorder, const std::function<void(double)>& progress) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  if (spec.window.moving && !spec.output.probes.empty())
    throw InputError(fmt::format("probe '{}': probes at a fixed x are not available with solver.window = \"moving\" "
                                 "(the track moves with the vehicle)",
                                 spec.output.probes.front().name));
  // Not const: a moving window advances model.origin (the solver reads it).
  CoupledModel model = assemble(spec);
  const int nw = model.wheels();
  const long steps = step_count(spec);
  std::optional<TrackWindow> window;
  if (spec.window.moving) {
    if (spec.scheme.kind != SchemeSpec::Kind::newmark)
      throw InputError("solver.window = \"moving\" is available with scheme = \"newmark\" only");
    window.emplace(model.track, spec.window.shift);
  }

  // Every wheel must stay on the rail for the whole run; on a moving window,
  // for the k·L (+ one step) the leading wheel runs before each shift.
  const double len = spec.track.length;
  const double travelled = static_cast<double>(steps) * spec.newmark.time_step * model.speed;
  const double run_on = window ? std::min(travelled, window->shift_length() + model.speed * spec.newmark.time_step)
                               : travelled;
  for (int j = 0; j < nw; ++j) {
    const double xa = model.wheel_x(j, 0.0), xb = xa + run_on;
    if (xa < 0 || xb > len) {
      if (window)
        throw InputError(fmt::format(
            "wheel '{}' would run from x = {:.4g} m to x = {:.4g} m on the moving track window [0, {:.4g}] m before "
            "the window moves by {:.4g} m: start the vehicle further back or lengthen the track",
            model.vehicle.wheels[j].name, xa, xb, len, window->shift_length()));
      throw InputError(fmt::format("wheel '{}' would run from x = {:.4g} m to x = {:.4g} m, outside the rail [0, {:.4g}] m",
                                   model.vehicle.wheels[j].name, xa, xb, len));
    }
  }
  // Moving window: the leading wheel, its window position at which the window
  // moves (at the step nearest to k·L past its start: robust to round-off, and
  // exactly every k·L/(vΔt) steps when that is a whole number), and the stretch
  // of roughness tabulated (the wheels and one shift ahead).
  int lead = 0;
  for (int j = 1; j < nw; ++j)
    if (model.vehicle.wheels[j].offset > model.vehicle.wheels[lead].offset) lead = j;
  const double lead_shift_at =
      model.wheel_x(lead, 0.0) + (window ? window->shift_length() - 0.5 * model.speed * spec.newmark.time_step : 0.0);
  std::size_t roughness_points = 0;
  auto cover_roughness = [&](double t) {
    if (!window) return;
    double a = std::numeric_limits<double>::infinity(), b = -a;
    for (int j = 0; j < nw; ++j) {
      a = std::min(a, model.global_x(j, t));
      b = std::max(b, model.global_x(j, t));
    }
    roughness_points = std::max(roughness_points, cover_sliding_roughness(model, a - 0.01,
                                                                          b + window->shift_length() +
                                                                              2 * model.speed * spec.newmark.time_step +
                                                                              0.01));
  };
  cover_roughness(0.0);

  Integrator solver(model, spec);
  solver.start(static_equilibrium(model, 0.0));

  // Channels.
  std::vector<std::string> names{"t_s"};
  for (const auto& w : model.vehicle.wheels)
    for (const char* q : {"x", "F", "zw", "zr", "delta"})
      names.push_back(fmt::format("{}_{}_{}", q, w.name, q[0] == 'F' ? "N" : "m"));
  std::vector<ProbeChannel> probes;
  for (const ProbeSpec& p : spec.output.probes) {
    for (ProbeQuantity q : p.quantities) {
      ProbeChannel c{q, p.target == ProbeTarget::rail, {}, -1};
      if (c.rail) {
        c.at = model.track.rail_at(p.x);
      } else {
        const int k = model.track.nearest_support(p.x);
        c.dof = p.target == ProbeTarget::sleeper ? model.track.sleeper_dof(k) : model.track.ballast_dof(k);
        if (c.dof < 0) throw InputError(fmt::format("probe '{}': the track has no ballast mass", p.name));
      }
      probes.push_back(c);
      names.push_back(fmt::format("{}_{}", p.name, suffix(q)));
    }
  }
  std::vector<double> row(names.size());
  auto fill_row = [&](const CoupledState& s) {
    std::size_t k = 0;
    row[k++] = s.time;
    for (int j = 0; j < nw; ++j) {
      row[k++] = model.global_x(j, s.time);
      row[k++] = s.force[j];
      row[k++] = s.vehicle_u[model.vehicle.wheels[j].body_dof];
      const auto& at = solver.wheel_points();
      double zr = model.track.rail_value(s.track_u, at[j]);
      for (int i = 0; i < nw; ++i) zr += model.track.bubble(at[j], at[i]) * s.force[i];
      row[k++] = zr;
      row[k++] = s.compression[j];
    }
    for (const ProbeChannel& c : probes) {
      const Eigen::VectorXd& x = c.quantity == ProbeQuantity::displacement ? s.track_u
                                 : c.quantity == ProbeQuantity::velocity   ? s.track_v
                                                                           : s.track_a;
      row[k++] = c.rail ? model.track.rail_value(x, c.at) : x[c.dof];
    }
  };

  RunSummary sum;
  sum.steps = steps;
  sum.time_step = spec.newmark.time_step;
  sum.window_roughness_points = static_cast<long>(roughness_points);
  sum.modal_modes = solver.modes();
  sum.modal_highest_frequency = solver.highest_mode_frequency();
  sum.track_dofs = model.track.dofs();
  sum.vehicle_dofs = model.vehicle.dofs();
  sum.dofs = sum.track_dofs + sum.vehicle_dofs;
  sum.hertz_coefficient = model.hertz_coefficient.empty() ? 0 : model.hertz_coefficient[0];
  sum.wheels.resize(nw);
  const CoupledState& s = solver.state();
  for (int j = 0; j < nw; ++j) {
    WheelSummary& w = sum.wheels[j];
    w.name = model.vehicle.wheels[j].name;
    w.static_force = w.max_force = w.min_force = s.force[j];
    w.x_of_max = model.global_x(j, 0.0);
  }
  if (recorder) {
    recorder->begin(names);
    fill_row(s);
    recorder->record(row);
  }
  // Full-rate force of each wheel for the post-processing (8 bytes per step and wheel).
  const PostprocessSpec& pp = spec.postprocess;
  std::vector<std::vector<double>> force_history(pp.enabled ? nw : 0);
  const long first_kept = pp.enabled ? static_cast<long>(std::ceil(pp.skip / spec.newmark.time_step - 1e-9)) : 0;
  // The low-pass maxima also keep the steps before the skip (lead-in of the filter).
  std::vector<std::vector<double>> lead_history(pp.enabled && !pp.lowpass_cutoffs.empty() ? nw : 0);
  if (pp.enabled)
    for (int j = 0; j < nw; ++j) {
      if (first_kept == 0) force_history[j].push_back(s.force[j]);
      else if (!lead_history.empty()) lead_history[j].push_back(s.force[j]);
    }
  const int every = std::max(1, spec.output.every);
  CoupledState shifted = s;  // work state of the window shifts (no allocation in the loop)
  const long report = std::max(1L, steps / 200);
  for (long n = 1; n <= steps; ++n) {
    try {
      solver.step();
    } catch (const NumericalError& e) {
      throw NumericalError(step_failure(e.what(), n, steps, spec, model, s));
    }
    sum.max_contact_iterations = std::max(sum.max_contact_iterations, solver.contact_iterations());
    for (int j = 0; j < nw; ++j) {
      WheelSummary& w = sum.wheels[j];
      const double f = s.force[j];
      if (f > w.max_force) {
        w.max_force = f;
        w.time_of_max = s.time;
        w.x_of_max = model.global_x(j, s.time);
      }
      w.min_force = std::min(w.min_force, f);
      if (f == 0.0) w.contact_loss += spec.newmark.time_step;
      if (pp.enabled && n >= first_kept) force_history[j].push_back(f);
      else if (!lead_history.empty()) lead_history[j].push_back(f);
    }
    if (recorder && n % every == 0) {
      fill_row(s);
      recorder->record(row);
    }
    if (progress && n % report == 0) progress(static_cast<double>(n) / steps);
    if (window && model.wheel_x(lead, s.time) >= lead_shift_at) {
      // Move the window by k bays (docs/theory.md §6.2) and restart the solver
      // from the shifted state: the same Newmark recursion continues.
      shifted = s;
      window->shift(shifted);
      ++sum.window_shifts;
      model.origin = static_cast<double>(sum.window_shifts) * window->shift_length();
      cover_roughness(s.time);
      solver.start(shifted);
    }
    if (stop_requested()) [[unlikely]] {  // SIGINT/SIGTERM: keep what is done (relaxed load)
      if (recorder && n % every != 0) {
        fill_row(s);
        recorder->record(row);
      }
      sum.interrupted = true;
      sum.interrupted_at = s.time;
      sum.steps = n;
      break;
    }
  }
  if (recorder) recorder->end();
  sum.window_roughness_points = static_cast<long>(roughness_points);
  for (auto& w : sum.wheels) w.impact_factor = w.max_force / w.static_force;
  if (pp.enabled && !sum.interrupted) sum.postprocess = postprocess(spec, sum, force_history, lead_history, first_kept);
  sum.wall_time = std::chrono::duration<double>(clock::now() - t0).count();
  return sum;
}

}  // namespace raildyn
