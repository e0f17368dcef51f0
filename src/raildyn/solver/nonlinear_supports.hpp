#pragma once
/// @file
/// The nonlinear support elements of a track (table and bilinear pads,
/// voided ballast; track/support_law.hpp) as local nonlinearities of the
/// solvers (docs/theory.md §1.9).
///
/// Track's K and C hold each element's reference linear part k_ref Δ + c Δ̇;
/// a solver adds the *correction* R = F(Δ, Δ̇) − (k_ref Δ + c Δ̇) as a force
/// −R on the upper DOF and +R on the lower DOF (displacements downwards,
/// compression Δ = u[upper] − u[lower] positive, R positive in compression
/// pushes the upper end up), i.e. the load vector −R b with
/// b = e_upper − e_lower (the ground, DOF −1, has no entry).
///
/// Within a time step Newmark's relations make the rate an affine function of
/// the compression, Δ̇₁ = a Δ₁ − w (a = γ/(βΔt), w = a Δ₀ + a4 Δ̇₀ + a5 Δ̈₀),
/// so each correction is a function R(Δ) of its own compression only; in
/// statics a = w = 0. For the pads the damping is the reference's, so R does
/// not depend on the rate at all.

#include <Eigen/Dense>
#include <array>
#include <memory>
#include <vector>

#include "raildyn/track/support_law.hpp"
#include "raildyn/track/track.hpp"

namespace raildyn {

enum class NonlinearKind { pad, ballast };

/// One nonlinear element: support `support`'s pad (rail → sleeper seat) or
/// ballast (sleeper seat → ballast mass or ground) under rail `rail`.
///
/// Its compression is a combination of track DOFs, Δ = Σ_k coef[k] u[dof[k]]
/// (dof −1: unused), i.e. b = Σ_k coef[k] e_dof[k]: one rail
/// b = e_upper − e_lower (rail − sleeper, sleeper − ballast mass; the ground
/// has no entry); on the rigid two-rail sleeper the seat is z_s + y φ_s
/// (Track::seat), e.g. the left pad's b = e_w − e_zs + (s/2) e_φ.
///
/// A void on distributed ballast under a beam sleeper (track/sleeper_void.hpp)
/// is one ballast element per sleeper node j of the lumped layer over its
/// span: Δ_j = w_j − z_b (the node's w and the seat's ballast block, or the
/// ground), with its own law `law` (the ballast k_f ℓ_j ‖ c_f ℓ_j and the
/// seat's gap); `layer_element` is the sleeper node j (−1 for the other
/// elements).
struct NonlinearElement {
  int support = 0;
  NonlinearKind kind = NonlinearKind::pad;
  int rail = 0;  ///< the rail seat: 0 (left, or the only rail) or 1 (right)
  std::array<int, 5> dof{-1, -1, -1, -1, -1};
  std::array<double, 5> coef{0, 0, 0, 0, 0};
  int layer_element = -1;                   ///< distributed void: the sleeper node; −1 otherwise
  std::shared_ptr<const SupportModel> law;  ///< null: the seat's model (element_model)
};

/// The nonlinear elements of a track, in support order (per support: the
/// left seat's pad, its ballast, then the right seat's). Empty for a linear
/// track.
std::vector<NonlinearElement> nonlinear_elements(const Track& track);

/// The model of the element's rail seat (SupportSpec::seat_model), or its own law.
const SupportModel& element_model(const Track& track, const NonlinearElement& e);

/// Adds scale · b to the vector v (the element's load pattern).
template <class Vector>
void add_pattern(const NonlinearElement& e, double scale, Vector&& v) {
  for (std::size_t k = 0; k < e.dof.size(); ++k)
    if (e.dof[k] >= 0) v[e.dof[k]] += scale * e.coef[k];
}

/// "sleeper 13 (x = 7.5 m) ballast" (sleepers counted from 1, as the input
/// counts them: [[track.void]] sleeper, "sleeper K" in zones), "… left ballast"
/// on two rails: for messages.
std::string describe(const Track& track, const NonlinearElement& e);

/// Compression Δ = bᵀu of the element for a track vector u.
template <class Vector>
double element_compression(const NonlinearElement& e, const Vector& u) {
  double d = 0;
  for (std::size_t k = 0; k < e.dof.size(); ++k)
    if (e.dof[k] >= 0) d += e.coef[k] * u[e.dof[k]];
  return d;
}

/// The element's full force law F(Δ, Δ̇) (support_law.hpp).
ElementForce element_force(const Track& track, const NonlinearElement& e, double compression, double rate);

/// The correction R = F − (k_ref Δ + c Δ̇) at (Δ, Δ̇), with its slopes.
ElementForce correction_force(const Track& track, const NonlinearElement& e, double compression, double rate);

/// The correction along the step's affine rate Δ̇ = a Δ − w, as a function of
/// Δ alone: value R(Δ) [N], slope dR/dΔ [N/m] (≤ 0: the reference part in K̂
/// is the stiffest), potential Π(Δ) = ∫ R dΔ [J] (from a fixed origin, for the
/// line search), and `kink`, the compression at which the law is not smooth
/// (a voided sleeper: where the ballast closes, max(g, Δ*) with Δ* the
/// compression at which k_b (Δ − g) + c_b Δ̇ = 0; the force jumps there when the
/// sleeper arrives with a speed), NaN for a pad.
struct StepLawValue {
  double force = 0;
  double slope = 0;
  double potential = 0;
  double kink = 0;
};
/// `side` decides the value exactly at the kink: ≤ 0 the open side (the
/// law's own convention, support_law.hpp), > 0 the closed side.
StepLawValue step_correction(const SupportModel& s, NonlinearKind kind, double a, double w, double compression,
                             int side = 0);

/// Tangent (k, c) of the element's full law at compression Δ and zero rate,
/// the closed side at a kink (Δ ≥ g counts as touching: a void of zero gap is
/// the bonded support). Used by the linearisation.
Kelvin tangent_element(const SupportModel& s, NonlinearKind kind, double compression);

/// The linear track that a frequency-domain command uses for a track with
/// nonlinear elements: each element replaced by its tangent Kelvin element
/// about the compressions of the track state `u` (nullptr: the unloaded track,
/// Δ = 0). A table or bilinear pad becomes the Kelvin pad of its tangent
/// slope; a voided ballast becomes the bonded ballast (k_b, c_b) if the
/// sleeper touches (Δ ≥ g), else no ballast (k = c = 0: the sleeper hangs on
/// its pad). A void on distributed ballast hangs (void_unsupported: the layer
/// over its span removed) when no sample of it touches, is bonded when all
/// touch, and is refused (NumericalError) when it touches in part (the
/// per-seat description cannot hold that state). `spec` is returned
/// unchanged when nothing is nonlinear.
TrackSpec linearised_track_spec(const Track& track, const Eigen::VectorXd* u = nullptr);

/// The same about the unloaded track (Δ = 0) from the spec alone, and the
/// sentence a command's summary.json carries ("" for a linear track).
TrackSpec linearised_track_spec(const TrackSpec& spec);
std::string linearisation_note(const TrackSpec& spec);

/// The sleepers that touch their ballast in state u (Δ ≥ g), per voided
/// rail seat, for summaries: pairs (support index, touching).
std::vector<std::pair<int, bool>> voided_contact_state(const Track& track, const Eigen::VectorXd& u);

}  // namespace raildyn
