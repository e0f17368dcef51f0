#pragma once
/// @file
/// Real (undamped) modes of the linear track (docs/theory.md §9):
///     K φ = ω² M φ,   φᵢᵀ M φⱼ = δᵢⱼ,   ω₁ ≤ ω₂ ≤ …
/// solved by Spectra's SymGEigsShiftSolver in shift-invert mode: for a shift
/// σ = (2π f_σ)² the Lanczos iteration runs on (K − σM)⁻¹ M, whose largest
/// eigenvalues 1/(ω² − σ) are the modes nearest to f_σ. K − σM is factorised
/// once per shift by a sparse LDLᵀ (Eigen::SimplicialLDLT, AMD ordering); the
/// number of negative pivots of that factorisation is, by Sylvester's law of
/// inertia, the number of eigenvalues below σ, which is used to prove that no
/// mode in the requested range was missed.
///
/// Damping (C) is ignored here: complex (damped, non-proportional) modes are
/// not implemented.
///
/// M may be singular: DOFs without mass (zero row and column of M, e.g. the
/// internal nodes of a three-parameter pad or four-parameter ballast) are
/// condensed statically before the eigen solution, K_c = K_rr − K_rz K_zz⁻¹ K_zr,
/// and restored in the shapes, φ_z = −K_zz⁻¹ K_zr φ_r. The modes are the
/// finite eigenvalues of (K, M) (there are n − n_massless of them); the
/// inertia count is that of K_c − σM_rr, equal to that of K − σM (§9).

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <limits>
#include <string>
#include <vector>

#include "raildyn/track/track.hpp"

namespace raildyn {

/// Which modes to compute.
struct ModeOptions {
  double f_min = 0;                                        ///< lowest frequency [Hz], ≥ 0
  double f_max = std::numeric_limits<double>::infinity();  ///< highest frequency [Hz], > f_min
  /// If > 0: only the `count` lowest modes with f ≥ f_min (and ≤ f_max).
  /// With f_max = inf, count must be > 0.
  int count = 0;
  int block = 48;  ///< modes asked from Spectra per shift (≥ 1)
};

/// Modes sorted by frequency; shapes are M-normalised columns (sign: the
/// largest-magnitude entry positive).
struct Modes {
  Eigen::VectorXd omega;                ///< [rad/s]
  Eigen::MatrixXd shapes;               ///< dofs × modes
  int shifts = 0;                       ///< shift-invert factorisations used
  Eigen::VectorXd frequencies() const;  ///< [Hz]
};

/// Modes of the pencil (K, M) (both symmetric, M positive semi-definite with
/// its massless DOFs held by K, K positive semi-definite) per `options`, by
/// shift-invert Lanczos (Spectra) on the condensed pencil.
/// @throws InputError (bad options), std::logic_error (M, K not square or of
/// different sizes), NumericalError (no convergence, singular shifted matrix,
/// or a mode count that disagrees with the inertia).
Modes sparse_modes(const Eigen::SparseMatrix<double>& M, const Eigen::SparseMatrix<double>& K,
                   const ModeOptions& options);

/// All (finite) modes by the dense Eigen::GeneralizedSelfAdjointEigenSolver
/// (small systems; the reference for sparse_modes), same condensation,
/// normalisation and signs.
Modes dense_modes(const Eigen::SparseMatrix<double>& M, const Eigen::SparseMatrix<double>& K);

/// Number of eigenvalues ω² of (K, M) below (2π f)² (Sylvester inertia of K − σM).
int modes_below(const Eigen::SparseMatrix<double>& M, const Eigen::SparseMatrix<double>& K, double f);

/// Where a mode lives (all shares in [0, 1]).
struct ModeParticipation {
  double rail_energy = 0;     ///< share of the kinetic energy ½ω²φᵀMφ in the rail DOFs
  double sleeper_energy = 0;  ///< … in the sleeper masses
  double ballast_energy = 0;  ///< … in the ballast masses
  /// Σ w(mid-span)² / (Σ w(mid-span)² + Σ w(above sleeper)²) over all bays
  /// between neighbouring supports: 1 = nodes above the sleepers, 0 = nodes at mid-span.
  double midspan_share = 0;
  /// Σ w_rail(x_i) z_sleeper,i / √(Σ w² Σ z²) over the supports: +1 rail and
  /// sleepers in phase, −1 in anti-phase.
  double rail_sleeper_correlation = 0;
  /// Two rails: Σ (w_left − w_right)² / Σ (w_left² + w_right²) · ½ over the
  /// rail nodes, 0 = both rails in phase (symmetric), 1 = in anti-phase
  /// (antisymmetric: roll), 0 on one rail.
  double antisymmetry = 0;
  /// Beam sleepers: the share of the sleepers' kinetic energy in their
  /// bending, i.e. not in the rigid-body bounce and roll (the least-squares
  /// fit a + b y of each sleeper's w subtracted, weighted by its mass), and
  /// the number of sign changes of w along the most moving sleeper (2: the
  /// first free–free bending mode). 0 otherwise.
  double sleeper_bending = 0;
  int sleeper_nodes = 0;
};

ModeParticipation mode_participation(const Track& track, const Eigen::VectorXd& phi);

/// One classic track resonance named among the computed modes.
struct ClassicResonance {
  std::string name;  ///< "ballast_on_subgrade", "full_track_on_ballast" or "sleeper_on_ballast", "rail_on_pads",
                     ///< "pinned_pinned", and on beam sleepers "sleeper_bending_1" … "_3"
  int mode = -1;     ///< index into the modes (0-based)
  double f = 0;      ///< [Hz]
  std::string reason;
};

/// Ballast energy share [–] from which the in-phase rail–sleeper mode is
/// named sleeper_on_ballast instead of full_track_on_ballast: the ballast
/// masses then take part in it (against the sleepers), so it is not the whole
/// track moving on the ballast.
inline constexpr double kBallastShareNamed = 0.05;

/// Names the classic resonances from the energy shares (any not found is
/// omitted; docs/theory.md §9):
///  - ballast_on_subgrade (tracks with ballast masses): the lowest mode with
///    rail and sleepers in phase (correlation > 0.5) and ballast energy share
///    ≥ 0.5 (cut-on of the band in which rail, sleepers and ballast bounce
///    together on the subgrade);
///  - full_track_on_ballast or sleeper_on_ballast: the lowest mode above it
///    (or from the first mode) with rail and sleepers in phase (correlation
///    > 0.5), sleeper energy share ≥ 0.3 and above the ballast share (cut-on
///    of the band in which rail and sleepers bounce together on the ballast);
///    named sleeper_on_ballast if its ballast share is ≥ kBallastShareNamed,
///    full_track_on_ballast otherwise (no ballast masses);
///  - rail_on_pads: the lowest mode above it with the rail in anti-phase with
///    the sleepers (correlation < −0.5) and rail energy share ≥ 0.5;
///  - pinned_pinned: among the modes above rail_on_pads with rail energy share
///    ≥ 0.9, the one with the largest mid-span share (≥ 0.9: nodes above the
///    sleepers, bending wavelength twice the sleeper spacing).
std::vector<ClassicResonance> classic_resonances(const Eigen::VectorXd& f_Hz, const std::vector<ModeParticipation>& p);

}  // namespace raildyn
