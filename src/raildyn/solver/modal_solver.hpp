#pragma once
/// @file
/// Time integration of the coupled vehicle–track model with the linear track
/// in complex modal coordinates (DIFF's method, seed 002 §3; docs/theory.md
/// §6.1) and the vehicle by Newmark, the nonlinear contact solved at the new
/// time level in every step (as NewmarkSolver).
///
/// Track: M ü + C u̇ + K u = f(t) = Σ_j N_j(x_j(t)) P_j(t), C non-proportional.
/// With the complex modes (λ_k, φ_k) of complex_modes.hpp (φᵀ(2λM + C)φ = 1)
///     η̇_k = λ_k η_k + p_k(t),   p_k = φ_kᵀ f,
///     u = Σ_k φ_k η_k + R f,    R = K⁻¹ + Σ_k φ_k φ_kᵀ / λ_k   (sums over the
/// kept modes and, for a pair, its conjugate; R f: the static response of the
/// truncated modes, the residual-flexibility correction). Over a step h the
/// modal load is taken linear in time (first-order hold), integrated exactly:
///     η_k(t₁) = e^{λh} η_k(t₀) + c0_k p_k(t₀) + c1_k p_k(t₁),
///     c1 = (e^{λh} − 1 − λh)/(λ²h),  c0 = (e^{λh} − 1)/λ − c1.
/// The contact compliance of the track at the wheels for a step is then
///     A_ij = Σ_k (c1_k + 1/λ_k) n_ik n_jk + N_iᵀ K⁻¹ N_j + bubble_ij,
/// n_ik = N_iᵀ φ_k, and δ + A P(δ) = δ̂ is solved by solve_contact.

#include <complex>
#include <vector>

#include <Eigen/SparseCholesky>
#include "raildyn/solver/complex_modes.hpp"
#include "raildyn/solver/coupled_model.hpp"
#include "raildyn/solver/newmark.hpp"
#include "raildyn/solver/time_integrator.hpp"

namespace raildyn {

struct ModalSettings {
  TimeSettings time;  ///< time_step Δt [s]; β, γ of the vehicle's Newmark integration
  /// Cut-off frequency f_c [Hz]: the pairs with damped frequency Im λ/2π ≤ f_c
  /// (and decay rate −Re λ ≤ 2000 1/s, deepened up to 2π f_c while deeper pairs
  /// are seen) and the real modes with |λ| ≤ 2π f_c are kept.
  /// 0 = not given (then `count` is required).
  double cutoff = 0;
  /// If > 0: keep at most the `count` modes of lowest |λ| (a conjugate pair is one mode).
  int count = 0;
  bool residual = true;  ///< static (residual-flexibility) correction of the truncated modes
};

/// The modal scheme (scheme = "modal").
class ModalSolver final : public TimeIntegrator {
 public:
  /// Computes the complex modes of the track and factorises K (residual) and
  /// the vehicle's Newmark matrix. The model must outlive the solver.
  /// @throws InputError for invalid settings or a track with nonlinear
  /// supports (voids, table/bilinear pads: use newmark or generalized_alpha),
  /// NumericalError (modes, singular K).
  ModalSolver(const CoupledModel& model, const ModalSettings& settings);
  ModalSolver(CoupledModel&&, const ModalSettings&) = delete;  // would dangle
  /// Same with the track's modes given (e.g. track_modes() computed once for
  /// several runs); those inside the cut-off / count of `settings` are kept.
  ModalSolver(const CoupledModel& model, const ModalSettings& settings, const ComplexModes& modes);
  ModalSolver(CoupledModel&&, const ModalSettings&, const ComplexModes&) = delete;

  /// The complex modes of `track` that `settings` asks for (cut-off, or a
  /// cut-off doubled from 1 kHz until `count` modes are found).
  static ComplexModes track_modes(const Track& track, const ModalSettings& settings);

  /// Sets the initial state (usually static_equilibrium()): the modal
  /// coordinates are its projection η_k = φ_kᵀ(C u₀ + M v₀ + λ_k M u₀).
  /// @throws std::logic_error if its sizes do not match the model.
  void start(const CoupledState& initial) override;

  /// Advances one time step. @throws std::logic_error before start(),
  /// NumericalError if the contact does not converge or the state is not finite.
  void step() override;

  /// The state. Track entries: only the `output_dofs` (all DOFs if none were
  /// set) are computed after each step; the others are NaN.
  const CoupledState& state() const override { return s_; }
  const std::vector<RailInterpolation>& wheel_points() const override { return at_; }
  int contact_iterations() const override { return iterations_; }
  std::string_view scheme() const override { return scheme_name(Scheme::modal); }
  bool full_track_state() const override { return all_dofs_; }
  int mode_count() const override { return static_cast<int>(modes_.size()); }
  double highest_mode_frequency() const override;

  /// Restricts the track DOFs of state() computed every step to `dofs` (the
  /// probes): each costs O(modes) per step, the full vectors O(n·modes).
  /// An empty list means all DOFs. Call before start().
  void set_output_dofs(std::vector<int> dofs);

  /// The kept modes (pairs first, then real modes).
  const std::vector<ComplexMode>& modes() const { return modes_; }
  int pair_count() const { return pairs_; }

 private:
  void init(const ComplexModes& modes);
  void fill_track(const Eigen::VectorXd& P);
  /// Element data of wheel j's current element (at_[j]): φ at its DOFs and,
  /// with the residual correction, K⁻¹ of its unit loads.
  void enter_element(int j);

  const CoupledModel& m_;
  ModalSettings set_;
  std::vector<ComplexMode> modes_;
  int pairs_ = 0;
  int nm_ = 0;                                              // modes kept
  Eigen::MatrixXcd phi_;                                    // n × nm, mode shapes (columns)
  Eigen::VectorXcd lambda_, inv_lambda_, e_, c0_, c1_, g_;  // per mode; g = c1 + 1/λ (or c1)
  Eigen::VectorXd weight_;                                  // 2 for a pair (plus its conjugate), 1 for a real mode
  Eigen::VectorXcd wc_, wg_;                                // weight as complex; weight ∘ g
  Eigen::VectorXcd eta_, hat_, p0_, p1_;
  Eigen::VectorXcd xu_, xv_, xa_, xr_;  // work vectors of fill_track
  Eigen::VectorXd ou_, ov_, oa_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> kstat_;  // K (residual correction; used at element changes only)
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, 4>> zs_;  // per wheel: K⁻¹ of its element's unit loads
  std::vector<Eigen::Matrix<std::complex<double>, Eigen::Dynamic, 4>>
      phie_;  // per wheel: φ at the element DOFs (nm × 4)
  std::vector<int> element_;
  Eigen::MatrixXcd n_;  // nm × nw, n_jk = N_jᵀ φ_k at t₁
  // Vehicle (Newmark, as NewmarkSolver).
  NewmarkConstants nc_;
  Eigen::LDLT<Eigen::MatrixXd> kv_;
  Eigen::MatrixXd hv_, vv_;
  Eigen::VectorXd qhat_, tmp_v_, work_v_;
  Eigen::MatrixXd compliance_;
  Eigen::VectorXd dhat_, delta_, hertz_;
  // Output DOFs of the track state.
  std::vector<int> out_;
  bool all_dofs_ = true;
  Eigen::MatrixXcd phi_out_;            // |out| × nm (rows of phi_ for the output DOFs), only if !all_dofs_
  Eigen::VectorXd res_prev_, res_now_;  // residual displacement at the output DOFs (previous, current)
  std::vector<RailInterpolation> at_;
  CoupledState s_;
  int iterations_ = 0;
  bool started_ = false;
  double t_start_ = 0;
  long steps_ = 0;
};

}  // namespace raildyn
