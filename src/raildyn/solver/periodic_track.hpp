#pragma once
/// @file
/// The infinite, periodically supported track (Floquet–Bloch theory) built
/// from the same finite-element cell as the finite track (docs/theory.md §7.1).
///
/// The rail is infinite; identical supports (track.hpp: pad → sleeper →
/// ballast [→ ballast mass → subgrade], any pad / ballast model: the massless
/// internal DOFs of the visco-elastic models are interior DOFs of the cell and
/// are condensed with the others) stand at x = j L for every integer j.
/// One *cell* of length L holds one support and `elements_per_bay` equal rail
/// elements (the mesh of the interior of a uniform finite Track, so the finite
/// and the infinite track are the same discrete physics).
///
/// Method (docs/theory.md §7.1): the cell's dynamic stiffness
/// D(ω) = K + iD_s + iωC − ω²M (D_s = η K_rail, the rail's loss factor) is
/// condensed onto its two boundary rail nodes (w, θ),
/// S(ω) (4×4). Its transfer matrix T maps the state (u, f) at one cell boundary
/// to the next one (u = (w, θ); f = (F, M) the force and moment that the part
/// of the rail on the left exerts on the part on the right). T has the Floquet
/// multipliers λ in pairs (λ, 1/λ): a Floquet wave has u_{j+1} = λ u_j at
/// consecutive cell boundaries. The waves that decay (or, without damping,
/// carry energy) towards +x span the response of the semi-infinite track to
/// the right of a boundary, which gives its exact boundary dynamic stiffness
/// Z_R (f = Z_R u); likewise Z_L for the track on the left. The receptance is
/// then solved on a short finite region of cells (an ordinary Track with free
/// ends) with Z_L and Z_R attached at its ends: exact for the infinite FE
/// track, whatever the length of the region.
///
/// Signs and units as everywhere (docs/theory.md §0): x along the rail [m],
/// displacements and forces positive downwards; receptances in m/N for a
/// harmonic force F e^{iωt}, ω = 2πf, f in Hz.

#include <array>
#include <complex>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "raildyn/track/track.hpp"

namespace raildyn {

/// One cell of an infinite periodically supported track (a description).
struct PeriodicCell {
  RailModel rail_model = RailModel::timoshenko;
  RailSection section;       ///< for euler_bernoulli, shear_stiffness is ignored
  double spacing = 0;        ///< support spacing = cell length L [m], > 0
  SupportModel support;      ///< the support of every cell
  int elements_per_bay = 6;  ///< equal rail elements per cell, ≥ 2
  /// The rail's loss factor η (structural damping η K_rail, TrackSpec) and the
  /// Rayleigh damping α M + β K of the cell (β also on the ballast shear
  /// element between cells): D(ω) = K + iη K_rail + iω(C + αM + βK) − ω²M.
  double rail_loss_factor = 0;
  RayleighDamping rayleigh;
  /// Two rails (TrackSpec::rails = 2, docs/theory.md §1.12, §7.1): both rails
  /// on the cell's sleeper (`sleeper`, seats `rail_seat_spacing` apart);
  /// `support` is the sleeper's and the left seat's, `right_seat` the right
  /// seat's when it differs. The cell boundaries then carry (w, θ) of both
  /// rails. One rail: rails = 1 and the rest is ignored.
  int rails = 1;
  double rail_seat_spacing = 0;
  SleeperSpec sleeper;
  std::optional<SupportModel> right_seat;
};

/// A point on a rail of the infinite track: x relative to a sleeper [m] and
/// the rail (0 left or the only rail, 1 right).
struct RailPosition {
  double x = 0;
  int rail = 0;
};

/// The cell of a uniform finite track: spacing of its supports, its first
/// support, rail model, section and elements per bay (and, on two rails, the
/// sleeper and the right seat). The supports must be
/// identical (pad and ballast models and values, sleeper, ballast mass,
/// subgrade, right seat) and equally spaced
/// (to 1e-9 L); with a single support, L = track length (as Track does).
/// Rail ends and extra nodes are ignored. Throws InputError naming
/// the first support that breaks the periodicity, or the first entry of
/// track.non_periodic (a zone, joint, void or explicit layout of the input),
/// and for two rails with ballast shear (not available).
PeriodicCell periodic_cell(const TrackSpec& track);

/// The Floquet waves of the cell at one frequency.
struct FloquetWaves {
  double f = 0;  ///< [Hz]
  /// Multipliers u_{j+1} = λ u_j between consecutive cell boundaries.
  /// [0], [1]: the two waves that go to +x (|λ| < 1, or |λ| = 1 with power
  /// flowing to +x); [2], [3]: their partners 1/λ[0], 1/λ[1], going to −x.
  /// With ballast shear (a ballast mass coupled to the next one) there are
  /// three waves each way: [0], [1], [2] to +x, [3], [4], [5] their partners.
  /// On two rails four each way: [0] … [3] to +x, [4] … [7] their partners.
  std::vector<std::complex<double>> lambda;
  /// Boundary dynamic stiffness [N/m, N/rad; N m/m, N m/rad] of the semi-infinite
  /// track on the right of a cell boundary (Z_R) and on its left (Z_L): the
  /// force and moment (F, M) to apply at the boundary node to move it by
  /// (w, θ) are Z (w, θ). Symmetric up to round-off. On two rails they are
  /// 4×4, on (w, θ) of the left rail, then of the right rail.
  /// With ballast shear they are 3×3, on (w, θ, z_b): z_b is the ballast mass
  /// of the first sleeper to the right of the boundary (docs/theory.md §7.1);
  /// Z_R includes that mass, Z_L only the shear element that reaches it.
  Eigen::MatrixXcd right_stiffness, left_stiffness;
};

/// Propagation constants μ of the two wave types: a wave going to +x has
/// u_{j+1} = e^{−μ} u_j, its partner going to −x has u_{j−1} = e^{−μ} u_j
/// (μ = ln λ of the partner with |λ| ≥ 1). Re μ ≥ 0 is the attenuation per cell
/// [Np] (8.686 Re μ / L is the decay rate in dB/m); Im μ ∈ (−π, π] the phase per
/// cell [rad]. mu[i][0] is the less attenuated wave at f[i].
struct PropagationConstants {
  std::vector<double> f;  ///< [Hz]
  /// Per frequency, sorted by Re μ: two wave types, three with ballast shear
  /// (the third one mostly a wave of the coupled ballast masses).
  std::vector<std::vector<std::complex<double>>> mu;
};

/// Stop zones: the frequency bands in which *both* waves are attenuated by
/// more than `threshold` [Np per cell], i.e. min Re μ > threshold (no wave
/// propagates). Band edges are interpolated linearly between the frequencies
/// of `p` (which must increase); a band open at the first or last frequency
/// ends there. Throws InputError for threshold ≤ 0, sizes that
/// differ or frequencies that do not increase.
std::vector<std::pair<double, double>> stop_zones(const PropagationConstants& p, double threshold);

/// The assembled infinite periodic track (constant once built).
class PeriodicTrack {
 public:
  /// Validates the cell (InputError: spacing ≤ 0, fewer than 2
  /// elements per bay, or anything Track rejects in the support or the rail)
  /// and assembles its FE matrices.
  explicit PeriodicTrack(const PeriodicCell& cell);

  const PeriodicCell& cell() const { return cell_; }
  /// Position of the cell boundaries relative to the sleepers, c ∈ (0, L):
  /// the boundaries are the rail nodes x = c + j L (an internal choice; the
  /// results do not depend on it).
  double boundary_offset() const { return cut_; }

  /// Floquet multipliers and semi-infinite boundary stiffnesses at f ≥ 0 [Hz].
  /// Throws InputError for f < 0 and NumericalError where the
  /// waves cannot be split into the two directions (exactly at a band edge of
  /// an undamped cell, where the infinite track's receptance is unbounded).
  FloquetWaves waves(double f) const;

  /// The same at a complex Laplace variable s [1/s], Re s > 0 (D = K + sC +
  /// s²M; s = iω is waves(ω/2π)): for the time-domain boundary kernel
  /// (nonreflecting_ends.hpp). Throws InputError for Re s ≤ 0 or a rail loss
  /// factor (no time-domain form here), NumericalError as waves().
  FloquetWaves waves_laplace(std::complex<double> s) const;

  /// Propagation constants at the frequencies `f` [Hz].
  PropagationConstants propagation_constants(const std::vector<double>& f) const;

  /// Rails of the cell: 1 or 2.
  int rails() const { return cell_.rails; }

  /// Receptances α(x_r, x_f, ω) = w(x_r)/F(x_f) [m/N] of the infinite track for a
  /// harmonic point force at x_force; positions relative to a sleeper (the
  /// sleepers are at x = j L, any integer j; x may be anywhere on the rail).
  /// Row i of the result belongs to f[i], column j to x_response[j]. The
  /// force and the responses are interpolated with the element shape
  /// functions, and the static element Green's function (bubble compliance)
  /// is added when x_r and x_f lie in one element, exactly as
  /// track_receptance does for the finite track. Throws InputError
  /// for f < 0 or non-finite positions; NumericalError as waves().
  Eigen::MatrixXcd receptances(double x_force, const std::vector<double>& x_response,
                               const std::vector<double>& f) const;

  /// The same on two rails: the force on rail `force.rail`, each response on
  /// its own rail (rails 0 … rails() − 1, else InputError). On one rail every
  /// rail is 0 and this is the function above.
  Eigen::MatrixXcd receptances(RailPosition force, const std::vector<RailPosition>& responses,
                               const std::vector<double>& f) const;

  /// One response point: receptances(x_force, {x_response}, f) as a vector.
  std::vector<std::complex<double>> receptance(double x_force, double x_response, const std::vector<double>& f) const;

 private:
  FloquetWaves floquet(double f, bool with_stiffness) const;

  PeriodicCell cell_;
  double cut_ = 0;
  bool shear_ = false;         // ballast shear: the ballast mass is a boundary DOF too
  int interior_ = 0;           // interior DOFs of the cell
  Eigen::MatrixXd K_, C_, M_;  // cell, DOFs ordered [w_L θ_L (z_b) | interior | w_R θ_R (z_b next)]
  Eigen::MatrixXd S_;          // structural damping η K_rail, same order; empty for η = 0
};

/// Receptance of the infinite track that continues the uniform finite track
/// `track` periodically (its cell: periodic_cell(track)), with x_force and
/// x_response in the coordinates of `track` (its supports keep their
/// positions; x may lie outside [0, length]). Same units and throws as
/// PeriodicTrack::receptance and periodic_cell.
std::vector<std::complex<double>> infinite_track_receptance(const TrackSpec& track, double x_force, double x_response,
                                                            const std::vector<double>& f);

}  // namespace raildyn
