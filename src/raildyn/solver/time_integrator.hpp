#pragma once
/// @file
/// One interface for the time integrators of the coupled vehicle–track model
/// (coupled_model.hpp), and the factory that picks one by name.
///
/// Every scheme advances CoupledState from t_n to t_{n+1} = t_start + (n+1) Δt
/// and solves the nonlinear Hertz contact at the new time level t_{n+1}
/// (contact_solve.hpp). The implementations:
///   newmark            NewmarkSolver (newmark.hpp): direct, β and γ as given;
///   modal              ModalSolver (modal_solver.hpp): the track in complex
///                      modal coordinates, the vehicle by Newmark;
///   generalized_alpha  GeneralizedAlphaSolver (generalized_alpha.hpp):
///                      Chung–Hulbert (1993) with numerical dissipation ρ∞.
/// A new scheme is one file (a class derived from TimeIntegrator) plus one
/// line in the table of time_integrator.cpp (docs/architecture.md).

#include <memory>
#include <string_view>
#include <vector>

#include "raildyn/solver/coupled_model.hpp"

namespace raildyn {

/// The time step and the settings shared by every scheme ([solver] of a case,
/// docs/input.md §4.7).
struct TimeSettings {
  double time_step = 0;  ///< Δt [s], > 0
  /// Newmark β (scheme newmark; the vehicle of scheme modal), 0 < β ≤ 1/2,
  /// with 2β ≥ γ (unconditional stability). Not used by generalized_alpha.
  double beta = 0.25;
  double gamma = 0.5;  ///< Newmark γ ∈ [1/2, 1] (γ > 1/2 adds numerical damping)
  /// Newton iterations allowed per contact solve (solve_contact); a step that
  /// needs more throws NumericalError. Library-level: the default converges in
  /// a few iterations on every valid case we know.
  int contact_iterations = 100;
  /// Steps the run will take (0: not known). Sizes the discrete-time kernel
  /// of non-reflecting track ends (scheme newmark, docs/theory.md §7.4): it
  /// covers the whole run when that is at most NewmarkSolver::kMaxEndKernel steps.
  long planned_steps = 0;
};

/// [solver] scheme: which TimeIntegrator a run uses.
enum class Scheme { newmark, modal, generalized_alpha };

/// The settings of the schemes beside TimeSettings (each read only for its scheme).
struct SchemeSettings {
  Scheme kind = Scheme::newmark;
  double modal_cutoff = 0;     ///< modal: cut-off frequency [Hz], 0 = not given (ModalSettings::cutoff)
  int modal_count = 0;         ///< modal: modes kept, 0 = not given
  bool modal_residual = true;  ///< modal: static correction of the truncated modes
  double spectral_radius = 1;  ///< generalized_alpha: ρ∞ ∈ [0, 1] (1: no numerical dissipation)
};

/// The name of a scheme as written in a case file ("newmark", "modal", "generalized_alpha").
std::string_view scheme_name(Scheme s);
/// Every scheme's name, in the order of the factory table (for the reader's choice list).
std::vector<std::string_view> scheme_names();
/// The scheme called `name`. @throws std::logic_error if there is none (the
/// reader checks the name against scheme_names() first).
Scheme scheme_from_name(std::string_view name);

/// A time integrator of the coupled model. The model it was made for must
/// outlive it.
class TimeIntegrator {
 public:
  virtual ~TimeIntegrator() = default;

  /// Sets the state at t_start = initial.time (usually static_equilibrium());
  /// may be called again to restart from another state (moving window).
  /// @throws std::logic_error if the state's sizes do not match the model.
  virtual void start(const CoupledState& initial) = 0;
  /// Advances one time step. @throws std::logic_error before start(),
  /// NumericalError if the contact does not converge or the state is not finite.
  virtual void step() = 0;
  /// The state after the last step (or start()).
  virtual const CoupledState& state() const = 0;
  /// Rail interpolation at each wheel for the current state.
  virtual const std::vector<RailInterpolation>& wheel_points() const = 0;
  /// Newton iterations of the last contact solve.
  virtual int contact_iterations() const = 0;

  /// The scheme's name (scheme_name()).
  virtual std::string_view scheme() const = 0;
  /// Whether state() carries every track DOF (the modal scheme computes only
  /// its output DOFs and leaves the others NaN).
  virtual bool full_track_state() const { return true; }
  /// Track modes kept (a conjugate pair counts once); 0 for a direct scheme.
  virtual int mode_count() const { return 0; }
  /// The highest natural frequency |λ|/2π of the kept modes [Hz]; 0 for a direct scheme.
  virtual double highest_mode_frequency() const { return 0; }
};

/// What make_integrator needs besides the model.
struct IntegratorSettings {
  TimeSettings time;
  SchemeSettings scheme;
  /// Track DOFs that the caller reads from state() after each step (probes);
  /// a scheme that does not compute every DOF computes at least these (and
  /// those under the wheels). Empty: none besides the wheels'.
  std::vector<int> output_dofs;
};

/// The integrator of `settings.scheme.kind`, chosen from the factory table.
/// `model` must outlive it.
/// @throws InputError for invalid settings (the case reader checks them
/// first), NumericalError if the scheme's matrices are singular (or, modal,
/// its modes fail).
std::unique_ptr<TimeIntegrator> make_integrator(const CoupledModel& model, const IntegratorSettings& settings);
std::unique_ptr<TimeIntegrator> make_integrator(CoupledModel&&, const IntegratorSettings&) = delete;  // would dangle

}  // namespace raildyn
