#pragma once
/// @file
/// Non-reflecting rail ends of a finite track in the frequency domain
/// (track.ends = "nonreflecting", docs/theory.md §7.4): beyond each rail end
/// the track continues as the semi-infinite periodic track of its end bay, and
/// its exact boundary dynamic stiffness Z_end(ω) is added to the finite
/// track's dynamic stiffness at the end's DOFs.
///
/// The continuation beyond the right end of a track whose last two supports
/// stand at x_{N−1} < x_N: the support x_N repeated at x_N + jL, j ≥ 1,
/// L = x_N − x_{N−1}, under the track's rail (section, model, elements per
/// bay, loss factor, Rayleigh damping; on two rails both rails on the end
/// sleeper, its right seat and the track's sleeper); likewise at the left end. Its
/// stiffness is condensed from a piece of two bays (from the rail end to a cell
/// boundary of PeriodicTrack) with the periodic track's Z_R (Z_L) attached at
/// the piece's far end: exact for the FE model of the continuation. When the
/// rail end lies on a node of the periodic mesh (overhang a multiple of
/// L/elements_per_bay, as for the uniform shorthand), the finite track with
/// these ends is the infinite periodic track, whatever its length.

#include <Eigen/Dense>
#include <array>
#include <complex>
#include <string>
#include <vector>

#include "raildyn/solver/periodic_track.hpp"
#include "raildyn/track/track.hpp"

namespace raildyn {

/// Whether the continuations of `spec`'s rail ends are defined, without
/// assembling the track: throws InputError as NonreflectingEnds would (the
/// message without a location; the reader adds track.ends').
void check_nonreflecting_ends(const TrackSpec& spec);

/// Throws InputError naming track.ends (TrackSpec::nonreflecting_ends) when
/// `spec` asks for non-reflecting ends, for `what` (e.g. "raildyn run, a
/// time-domain simulation") that cannot use them; nothing otherwise.
void refuse_nonreflecting_ends(const TrackSpec& spec, const std::string& what);

/// The discrete-time boundary of one end for Newmark's average-acceleration
/// scheme (docs/theory.md §7.4; NewmarkSolver uses it in `run`): the
/// continuation's boundary force on the end DOFs is that of the matrices
/// mass, damping, stiffness (M∞, C∞, K∞: the part of Z(s) that grows as
/// s → ∞, integrated by the same scheme) plus the residual kernel,
/// f_n = −Σ_k kernel[k] u_{n−k} (kernel[0] implicit, in the effective stiffness).
struct NewmarkBoundary {
  double dt = 0;  ///< [s]
  Eigen::MatrixXd mass, damping, stiffness;
  std::vector<Eigen::MatrixXd> kernel;
  /// Z_end(0), the continuation's static stiffness K∞ + Σ_{k≥0} h_k (all
  /// terms, not only those kept): a track at rest in a static state u0 feels
  /// −Z_end(0) u0 from its ends.
  Eigen::MatrixXd static_stiffness;
};

/// The `far` of laplace_stiffness that raildyn run uses [1/s] (the test of
/// docs/validation.md "Absorbing ends" too).
inline constexpr double kNonreflectingFar = 1e7;

/// The two continuations of a finite track (constant once built; its
/// stiffness() may be called from several threads).
class NonreflectingEnds {
 public:
  /// Builds the continuations of `track`'s rail ends (the track's spec need not
  /// ask for nonreflecting ends). Throws InputError when they are not
  /// defined: fewer than two supports, ballast shear on two rails, a rail overhang beyond the
  /// end support of a bay or more (x_1 ≥ L at the left end), a rail zone or a
  /// joint between an end support and its rail end, or a support model the
  /// periodic track does not take.
  explicit NonreflectingEnds(const Track& track);

  /// DOFs of the finite track the continuation of end `side` (0 left, 1
  /// right) acts on: the rail end's (w, θ) (on two rails the left rail's,
  /// then the right rail's: the continuation's sleepers couple them) and,
  /// with ballast shear (one rail only), the
  /// ballast mass of the end support (coupled to the next one by the shear
  /// element beyond the end).
  const std::vector<int>& dofs(int side) const { return ends_[side].finite_dofs; }

  /// Z_end(ω) [N/m, N/rad; N m/m, N m/rad] on dofs(side) at f ≥ 0 [Hz]: the
  /// forces the continuation exerts are −Z_end u, so Z_end is added to the
  /// dynamic stiffness. Symmetric. Throws NumericalError as PeriodicTrack::waves.
  Eigen::MatrixXcd stiffness(int side, double f) const;

  /// Z_end(s) at a complex Laplace variable s, Re s > 0 (η = 0): from the
  /// Floquet waves for |s| ≤ far [1/s], beyond it from the piece alone with a
  /// free far end (the waves die within it there).
  Eigen::MatrixXcd laplace_stiffness(int side, std::complex<double> s, double far) const;

  /// Z_end(0) [N/m …] on dofs(side): the continuation's static stiffness
  /// (η = 0; from laplace_stiffness at two small real s, extrapolated to 0).
  Eigen::MatrixXd static_stiffness(int side, double far) const;

  /// The Newmark boundary of end `side` for the time step dt [s]: `terms`
  /// kernel terms from `points` ≥ 2 terms samples of the residual on |z| = r
  /// (r^−points = 10⁻⁸); `far` as laplace_stiffness.
  NewmarkBoundary newmark_boundary(int side, double dt, int terms, int points, double far) const;

 private:
  /// One continuation: a piece of two bays from the rail end to a cell
  /// boundary of `periodic`, whose Z_L or Z_R closes it.
  struct Continuation {
    PeriodicTrack periodic;
    bool left = false;
    Eigen::MatrixXd K, C, M, S;    // the piece's, with the shear DOFs beyond it; S empty for η = 0
    std::vector<int> interface;    // piece DOFs shared with the finite track, as finite_dofs
    std::vector<int> boundary;     // piece DOFs that periodic's Z acts on (its order)
    std::vector<int> finite_dofs;  // the finite track's DOFs of `interface`
  };
  /// Z of `e` at s (σ multiplies the structural damping: i at a real
  /// frequency, 0 in the Laplace domain), closed by `closing` (Z_R or Z_L at the
  /// piece's far end; null: a free far end).
  static Eigen::MatrixXcd condensed(const Continuation& e, std::complex<double> s, std::complex<double> sigma,
                                    const Eigen::MatrixXcd* closing);

  std::vector<Continuation> ends_;  // [0] left, [1] right
};

}  // namespace raildyn
