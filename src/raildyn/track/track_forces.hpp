#pragma once
/// @file
/// Forces in the track from a track state (u, v): the rail pad and ballast
/// force of a support, the ballast pressure under the sleeper, and the rail's
/// bending moment, bending stress and shear force (docs/theory.md §8.1).
///
/// Signs and units:
/// - Support forces [N] are positive in *compression* (support_law.hpp): the
///   pad force pushes the rail up and the sleeper down. In statics the pad
///   forces (and the ballast forces) of all supports sum to the wheel loads,
///   less what the rail ends carry.
/// - Ballast pressure [Pa] = ballast force / SupportModel::bearing_area,
///   positive in compression.
/// - The bending moment M [N m] is positive *sagging* (tension at the rail
///   foot, the rail under a wheel), the shear force Q = dM/dx [N]; with w, θ
///   positive downwards M = −EI dθ/dx and Q = κGA (dw/dx − θ) (Timoshenko) or
///   −EI d³w/dx³ (Euler–Bernoulli), from the element's own shape functions
///   (beam_element.hpp). Q drops by P across a downward point force P.
/// - Bending stress σ = M / W [Pa] (W = RailSection::section_modulus): the
///   stress at the extreme fibre W refers to, positive in tension at the foot
///   for W of the foot.
///
/// Where the rail is evaluated at a node (Track::rail_at), the element to the
/// right of the node is used (the left one at the right rail end): Q jumps
/// there by a support's pad force, and a one-sided value is the shear just
/// right of the node, Q(x⁺); M is continuous in the beam, and the two
/// elements' values differ only by the discretisation error of a loaded
/// element, which the in-element correction below removes.

#include <Eigen/Dense>
#include <vector>

#include "raildyn/track/track.hpp"

namespace raildyn {

/// The support nearest to x in a list sorted by position (the first of two at
/// the same distance), as Track::nearest_support. @throws std::logic_error
/// for an empty list.
int nearest_support_index(const std::vector<SupportSpec>& supports, double x);

/// The rail section a spec puts at x: that of the rail zone with from ≤ x < to
/// (to inclusive at the rail's right end, as Track::rail_at takes the element
/// to the right of a node) on `rail` (a zone with rail −1 is on every rail),
/// else spec.section.
const RailSection& rail_section_at(const TrackSpec& spec, double x, int rail = 0);

/// Pad force of support i [N], compression positive, from displacements u and
/// velocities v of the track state: Kelvin, table and bilinear through
/// pad_force_law (Δ = w_rail − z_sleeper); the three-parameter pad as the force
/// in its series spring, k_p1 (w_rail − z_pad node), equal to that in
/// [k_p2 ‖ c_p] because the pad node is massless.
double pad_force(const Track& track, int i, const Eigen::VectorXd& u, const Eigen::VectorXd& v, int rail = 0);

/// Ballast force of support i [N], compression positive: sleeper → ground, or
/// → ballast mass when there is one (Δ = z_sleeper − z_below). Kelvin and
/// voided through ballast_force_law; the four-parameter ballast as the force
/// in its upper set, k_b1 Δ₁ + c_b1 Δ̇₁ (Δ₁ = z_sleeper − z_ballast node).
/// Two rails (`rail` 0 left, 1 right): the pad and ballast under that rail's
/// seat, z_sleeper the seat's displacement (Track::seat); with the beam
/// sleeper's distributed ballast, the foundation force under that rail's half
/// of the sleeper, ∫ (k_f w + c_f ẇ) dy over y < 0 (left) or y > 0 (right).
double ballast_force(const Track& track, int i, const Eigen::VectorXd& u, const Eigen::VectorXd& v, int rail = 0);

/// Ballast pressure under the sleeper of support i [Pa] = ballast_force /
/// bearing_area. @throws InputError when the support has no bearing_area.
double ballast_pressure(const Track& track, int i, const Eigen::VectorXd& u, const Eigen::VectorXd& v, int rail = 0);

/// The track DOFs pad_force / ballast_force of support i read (for a solver
/// that computes only some DOFs).
std::vector<int> support_force_dofs(const Track& track, int i);

/// A point force on the rail [N] (positive downwards) at an interpolation
/// point: a wheel's contact force.
struct RailPointForce {
  RailInterpolation at;
  double force = 0;
};

/// Bending moment and shear force of the rail at `at` (Track::rail_at) for
/// the displacements u: from the element's shape functions, plus, for each
/// point force inside the same element, its clamped-element section forces
/// (beam_bubble_section_forces) — the analogue of the displacement bubble
/// (docs/theory.md §1.3), which makes M and Q exact in statics wherever the
/// wheels are (the shape functions alone: exact only with the forces at
/// nodes, error O(P ℓ) in M inside a loaded element of length ℓ).
BeamSectionForces rail_section_forces(const Track& track, const RailInterpolation& at, const Eigen::VectorXd& u,
                                      const std::vector<RailPointForce>& forces = {});

/// Bending stress σ = M / W [Pa] at `at`, W the section modulus of the
/// element's section. @throws InputError when the section has no
/// section_modulus.
double bending_stress(const Track& track, const RailInterpolation& at, const Eigen::VectorXd& u,
                      const std::vector<RailPointForce>& forces = {});

}  // namespace raildyn
