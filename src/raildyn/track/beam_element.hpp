#pragma once
/// @file
/// Two-node rail beam element: Euler–Bernoulli (Hermite cubic) and
/// Rayleigh–Timoshenko with interdependent interpolation (IIE, Friedman &
/// Kosmatka 1993), which is free of shear locking and exact for a static
/// point load at the nodes.
///
/// Axes and signs (docs/theory.md §1): x along the rail, w vertical
/// displacement positive *downwards*, θ rotation of the cross-section with
/// θ = dw/dx in the Euler–Bernoulli limit. Element DOFs [w1, θ1, w2, θ2].
///
/// Both formulations share one set of shape functions parametrised by the
/// shear parameter Φ = 12 EI / (κGA ℓ²) (Φ = 0: Euler–Bernoulli). The element
/// matrices are integrated from these shape functions, and the rail is
/// evaluated and loaded at an arbitrary x with the *same* functions, so the
/// moving wheel sees exactly the element's own interpolation (SPEC §4,
/// node-passing ripple).

#include <Eigen/Dense>

namespace raildyn {

/// Section properties of the rail (per rail, SI).
struct RailSection {
  double bending_stiffness = 0;  ///< EI [N m^2]
  double mass_per_length = 0;    ///< m = ρA [kg/m]
  double shear_stiffness = 0;    ///< κGA [N]; 0 means rigid in shear (Euler–Bernoulli)
  double rotary_inertia = 0;     ///< ρI [kg m]; 0 means no rotary inertia
  /// Elastic section modulus W = I / y_max [m^3] for the bending stress
  /// σ = M / W (output only; 0 = not given). Does not enter any matrix.
  double section_modulus = 0;

  bool operator==(const RailSection&) const = default;
};

/// Values of the element's displacement and rotation shape functions at a point.
struct BeamShape {
  Eigen::Vector4d w;      ///< w(ξ) = w · [w1 θ1 w2 θ2]
  Eigen::Vector4d theta;  ///< θ(ξ) = theta · [w1 θ1 w2 θ2]
};

/// Shape functions at local coordinate ξ = (x − x1)/ℓ ∈ [0, 1] of an element of
/// length ℓ [m] and shear parameter phi = 12EI/(κGA ℓ²) (0 for Euler–Bernoulli).
BeamShape beam_shape(double xi, double length, double phi);

/// Derivatives d/dx of the shape functions (w' and θ'), [1/m].
BeamShape beam_shape_dx(double xi, double length, double phi);

/// Element stiffness (bending + shear) and consistent mass (translational +
/// rotary) matrices, DOFs [w1 θ1 w2 θ2].
struct BeamElementMatrices {
  Eigen::Matrix4d stiffness;
  Eigen::Matrix4d mass;
};

/// Integrates K = ∫ EI θ'ᵀθ' + κGA (w' − θ)ᵀ(w' − θ) dx and
/// M = ∫ m wᵀw + ρI θᵀθ dx exactly (4-point Gauss quadrature: exact to degree 7,
/// the integrands are of degree ≤ 6).
/// With shear_stiffness = 0 the element is Euler–Bernoulli (Φ = 0, no shear term).
BeamElementMatrices beam_element_matrices(const RailSection& section, double length);

/// Static deflection at ξ of the element clamped at both ends under a unit
/// load at the same ξ [m/N]:
///     c(ξ) = a³/(3EI) + a/κGA − N₃₄(ξ)ᵀ K₂₂⁻¹ N₃₄(ξ),   a = ξℓ,
/// (cantilever flexibility minus the node-2 correction; K₂₂ is the node-2
/// block of the exact element stiffness). Added to the interpolated rail
/// displacement under a point force, it makes the displacement under the
/// force exact for the static beam: w(x_P) = N(x_P)ᵀ u + c(ξ_P) P. Without it
/// the shear strain, constant per element, pins the slope discontinuity that
/// belongs under the wheel to the nodes, which makes a Timoshenko rail ripple
/// at v/ℓ (docs/theory.md §1.3). c ≥ 0, c(0) = c(1) = 0, c = O(ℓ) (shear) + O(ℓ³).
double beam_bubble_compliance(const RailSection& section, double length, double xi);

/// Green's function of the element clamped at both ends [m/N]: static
/// deflection at ξ_r under a unit force at ξ_f,
///     G(ξ_r, ξ_f) = g(a_r, a_f) − N₃₄(ξ_r)ᵀ K₂₂⁻¹ N₃₄(ξ_f),
/// with the cantilever Green's function g(a_r, a_f) = a²(3b − a)/(6EI) + a/κGA,
/// a = min(a_r, a_f), b = max(a_r, a_f). G is symmetric, zero at the nodes,
/// and G(ξ, ξ) = c(ξ). `node2_flexibility` is beam_node2_flexibility().
double beam_bubble_green(const RailSection& section, double length, double xi_response, double xi_force,
                         const Eigen::Matrix2d& node2_flexibility);

/// K₂₂⁻¹: flexibility of node 2 of the element clamped at node 1.
Eigen::Matrix2d beam_node2_flexibility(const RailSection& section, double length);

/// Shear parameter Φ = 12 EI/(κGA ℓ²); 0 when shear_stiffness = 0.
double shear_parameter(const RailSection& section, double length);

// --- Section forces (docs/theory.md §8.1) -----------------------------------
//
// Sign convention of the section forces: the bending moment M is positive
// *sagging* (the railway convention: tension at the rail foot, as under a
// wheel), the shear force is Q = dM/dx. With w and θ positive downwards this is
//     M = −EI dθ/dx,   Q = κGA (dw/dx − θ) (Timoshenko),  Q = −EI d³w/dx³ (Euler–Bernoulli),
// and a downward point force P makes Q drop by P: Q(x_P⁺) − Q(x_P⁻) = −P.

/// Second derivatives d²/dx² of the shape functions (w'' and θ''), [1/m²].
/// θ'' is constant in an element (θ is quadratic); with Φ = 0, θ = w' and
/// θ'' = w'''.
BeamShape beam_shape_dx2(double xi, double length, double phi);

/// Bending moment [N m] and shear force [N] at a point of the rail.
struct BeamSectionForces {
  double moment = 0;  ///< M, positive sagging
  double shear = 0;   ///< Q = dM/dx
};

/// Section forces at ξ_r of the element clamped at both ends under a unit
/// downward force at ξ_f (per newton: [m] and [-]), the section-force
/// counterpart of beam_bubble_green:
///     M_b(x) = M₁ + Q₁ x − ⟨x − a⟩,   Q_b(x) = Q₁ − [x ≥ a],   x = ξ_r ℓ, a = ξ_f ℓ,
/// with the end values M₁, Q₁ from the clamp at x = ℓ (θ(ℓ) = w(ℓ) = 0):
///     ℓ M₁ + ℓ²/2 Q₁ = b²/2,
///     ℓ²/2 M₁ + (ℓ³/3 + ℓ EI/κGA) Q₁ = b³/3 + a b²/2 + b EI/κGA,   b = ℓ − a
/// (EI/κGA = 0 for Euler–Bernoulli). Added to the section forces of the
/// element's shape functions under the nodal values, it makes M and Q exact
/// for the static beam with a point force inside the element (the shape
/// functions alone give a moment linear in the element, without the kink
/// under the force). At ξ_r = ξ_f the shear is the value just after the force
/// (x_P⁺). Zero when ξ_f is 0 or 1 (a nodal force).
BeamSectionForces beam_bubble_section_forces(const RailSection& section, double length, double xi_response,
                                             double xi_force);

}  // namespace raildyn
