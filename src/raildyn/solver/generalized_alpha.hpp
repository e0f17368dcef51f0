#pragma once
/// @file
/// The generalized-α scheme (Chung & Hulbert 1993) for the coupled
/// vehicle–track model, the nonlinear contact solved at the new time level
/// in every step (scheme = "generalized_alpha"; docs/theory.md §6.3).
///
/// For each subsystem (track, vehicle) M ü + C u̇ + K u = f(t), with
/// x_{n+1−α} = (1 − α) x_{n+1} + α x_n, the balance is imposed at shifted levels
///     M a_{n+1−αm} + C v_{n+1−αf} + K u_{n+1−αf} = (1 − αf) f_{n+1} + αf f_n,
/// with Newmark's relations for u_{n+1}, v_{n+1} (β, γ). Chung–Hulbert's choice
/// for a spectral radius ρ∞ ∈ [0, 1] at ωΔt → ∞:
///     αm = (2ρ∞ − 1)/(ρ∞ + 1),  αf = ρ∞/(ρ∞ + 1),
///     γ = ½ − αm + αf,          β = ¼ (1 − αm + αf)²
/// is second order, unconditionally stable, and dissipates the high
/// frequencies with as little low-frequency damping as possible. HHT-α
/// (Hilber–Hughes–Taylor 1977) is the case αm = 0 (ρ∞ ∈ [½, 1]). At ρ∞ = 1
/// (αm = αf = ½) the scheme is the mean of the balance at t_n and t_{n+1}:
/// from a consistent initial state it gives the average-acceleration Newmark
/// solution (β = ¼, γ = ½) up to round-off.
///
/// Force: f_{n+1} = Σ_j N_j(x_j(t_{n+1})) P_j(t_{n+1}) on the track and
/// load − Σ_j b_j P_j(t_{n+1}) on the vehicle; f_n the same at t_n (positions
/// and forces of the previous step). Divided by (1 − αf), a step is
///     K̂ u_{n+1} = Σ_j N_j P_j + h_n,  K̂ = K + a1 C + (1 − αm)/(1 − αf) a0 M,
/// h_n from the state at t_n (a0…a5 of NewmarkConstants for β, γ); the
/// contact is then solved as in NewmarkSolver (newmark.hpp, steps 1–4): the
/// same banded factorisation of K̂, the same compliance A at the wheels and
/// the same Newton solve of δ + A P(δ) = δ̂ (contact_solve.hpp) with the
/// Hertz law and the irregularity at t_{n+1}. Nonlinear supports
/// (support_coupling.hpp, docs/theory.md §1.9): their corrections R are
/// loads like the contact forces, R_{n+1} solved with the contact (rate from
/// Newmark's relation with the scheme's β, γ), r R_n in h_n.

#include "raildyn/solver/banded.hpp"
#include "raildyn/solver/coupled_model.hpp"
#include "raildyn/solver/newmark.hpp"
#include "raildyn/solver/support_coupling.hpp"
#include "raildyn/solver/time_integrator.hpp"

namespace raildyn {

/// αm, αf, β, γ of a generalized-α scheme.
struct GeneralizedAlphaParameters {
  double alpha_m = 0.5;
  double alpha_f = 0.5;
  double beta = 0.25;
  double gamma = 0.5;
  /// Chung–Hulbert's optimal parameters for ρ∞ (see the file comment).
  /// @throws InputError unless 0 ≤ ρ∞ ≤ 1.
  static GeneralizedAlphaParameters chung_hulbert(double spectral_radius);
  /// HHT-α: αm = 0, αf = (1 − ρ∞)/(1 + ρ∞), γ = ½ + αf, β = ¼ (1 + αf)².
  /// @throws InputError unless ½ ≤ ρ∞ ≤ 1.
  static GeneralizedAlphaParameters hht(double spectral_radius);
};

/// The spectral radius of the amplification matrix of the scheme for the
/// undamped oscillator ü + ω² u = 0 at Ω = ωΔt (the largest |eigenvalue| of
/// the map (u_n, Δt v_n, Δt² a_n) → (u_{n+1}, …)). 1 for every Ω at ρ∞ = 1;
/// tends to ρ∞ as Ω → ∞ for chung_hulbert(ρ∞).
double amplification_spectral_radius(const GeneralizedAlphaParameters& p, double omega_dt);

class GeneralizedAlphaSolver final : public TimeIntegrator {
 public:
  /// Factorises K̂ of track and vehicle. The model must outlive the solver.
  /// Uses settings.time_step and contact_iterations (not beta, gamma).
  /// @throws InputError for Δt ≤ 0 or parameters outside αm ≤ αf ≤ ½,
  /// γ = ½ − αm + αf, β ≥ ¼ + ½ (αf − αm) (unconditional stability);
  /// NumericalError if K̂ is singular.
  GeneralizedAlphaSolver(const CoupledModel& model, const TimeSettings& settings,
                         const GeneralizedAlphaParameters& parameters);
  GeneralizedAlphaSolver(CoupledModel&&, const TimeSettings&, const GeneralizedAlphaParameters&) = delete;

  /// Sets the state at t_n = initial.time, its force and compression
  /// included (f_n of the first step). @throws std::logic_error if its sizes
  /// do not match the model.
  void start(const CoupledState& initial) override;
  /// @throws std::logic_error before start(), NumericalError if the contact
  /// does not converge or the state is not finite.
  void step() override;

  const CoupledState& state() const override { return s_; }
  const std::vector<RailInterpolation>& wheel_points() const override { return at_; }
  int contact_iterations() const override { return iterations_; }
  std::string_view scheme() const override { return scheme_name(Scheme::generalized_alpha); }
  const GeneralizedAlphaParameters& parameters() const { return par_; }

 private:
  const CoupledModel& m_;
  TimeSettings set_;
  GeneralizedAlphaParameters par_;
  NewmarkConstants nc_;
  double cm_ = 1, r_ = 1, rm_ = 1;  // (1 − αm)/(1 − αf), αf/(1 − αf), αm/(1 − αf)
  BandedCholesky kt_;
  Eigen::VectorXd work_, uhat_;
  Eigen::LDLT<Eigen::MatrixXd> kv_;
  Eigen::MatrixXd bv_, hv_, vv_;  // B (vehicle contact vectors), K̂_v⁻¹ B, Bᵀ K̂_v⁻¹ B
  Eigen::VectorXd qhat_, wv_;
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, 4>> z_;  // per wheel: K̂⁻¹ of its element's unit loads
  std::vector<int> element_;
  Eigen::MatrixXd compliance_;
  Eigen::VectorXd dhat_, delta_, hertz_, force_;
  std::vector<RailInterpolation> at_;
  SupportCoupling supports_;  // the nonlinear supports (inactive for a linear track)
  CoupledState s_;
  int iterations_ = 0;
  bool started_ = false;
  double t_start_ = 0;
  long steps_ = 0;
  // contact_filter = "wheel" over a joint gap (solver/deformed_contact.hpp), as NewmarkSolver.
  bool deformed_ = false;
  std::vector<double> extra_;
};

}  // namespace raildyn
