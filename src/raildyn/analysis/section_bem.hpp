#pragma once
/// @file
/// Sound radiation of an infinitely long vibrating prismatic body (a rail) by
/// a 2D boundary-element model of its cross-section (docs/theory.md §14.2).
///
/// Axes of the cross-section: y lateral, z vertical upwards [m]; the section
/// is a simple polygon (either orientation; it is oriented counter-clockwise
/// internally so that the normal n points out of the body into the air).
/// Time convention e^{−iωt}, k = ω/c.
///
/// The exterior Neumann problem for the pressure amplitude p, with
/// ∂p/∂n = iωρ v_n on the surface (v_n the outward normal velocity), is solved
/// by the Kirchhoff–Helmholtz boundary integral equation (Kirkup 2007, ch. 3)
///     ½ p(x) − ∫_S p(y) ∂G/∂n_y ds_y = −∫_S G(x, y) ∂p/∂n(y) ds_y,
///     G = (i/4) H_0^{(1)}(k|x − y|),
/// with straight constant elements (collocation at element midpoints; the log
/// singularity of the self term integrated analytically) and CHIEF points
/// (interior points where the same integral must vanish) added as extra
/// equations, solved in least squares, to remove the non-uniqueness at the
/// interior Dirichlet eigenfrequencies. Elements are at most
/// λ/elements_per_wavelength and at most max_element_length long.
///
/// Outputs: the radiated power per unit length W' = ½ Re ∫_S p v_n* ds [W/m],
/// the radiation efficiency σ = W' / (ρ c P ⟨v_n²⟩) with
/// ⟨v_n²⟩ = (1/P)∫_S ½|v_n|² ds (σ → 1 at high ka), and, for a rigid-body
/// translation V, the efficiency referred to the translation velocity,
/// σ_V = W' / (ρ c P ½|V|²) (so that W' = ρ c σ_V P ⟨v²⟩ with ⟨v²⟩ the mean
/// square of the rail's velocity, the form of the rolling-noise model).
/// The field at a point x in the air (near or far) follows from the surface
/// solution by p(x) = ∫_S [p ∂G/∂n_y − G ∂p/∂n_y] ds_y (an exact consequence
/// of the 2D model: valid at any distance as long as the rail vibrates
/// uniformly along x over a length ≫ the distance, see theory §14.2).

#include <complex>
#include <functional>
#include <span>
#include <string_view>
#include <vector>

#include "raildyn/analysis/radiation.hpp"

namespace raildyn::analysis {

/// A point of the cross-section plane [m].
struct SectionPoint {
  double y = 0;  ///< [m] lateral
  double z = 0;  ///< [m] vertical, upwards
};

/// A cross-section: a simple polygon of at least 3 vertices, given once
/// (the closing edge from the last vertex back to the first is implied).
struct SectionPolygon {
  std::vector<SectionPoint> vertices;
};

/// @throws InputError naming the offending vertex/edges if the polygon has
/// fewer than 3 vertices, a non-finite coordinate, a zero-length edge
/// (repeated vertex, including a last vertex equal to the first), zero area,
/// or two edges that intersect (self-intersection).
void validate_section(const SectionPolygon& section);

/// Perimeter P [m] and area A [m²] (A > 0 for either orientation).
double section_perimeter(const SectionPolygon& section);
double section_area(const SectionPolygon& section);

/// True iff the point is strictly inside the polygon (even–odd rule).
bool section_contains(const SectionPolygon& section, SectionPoint point);

/// Built-in rail sections, simplified polygons of the EN 13674-1 profiles
/// (docs/theory.md §14.2 states the dimensions used and the area obtained):
/// "UIC60" (60E1) and "UIC54" (54E1); foot centred at y = 0, foot bottom at z = 0.
/// @throws InputError listing the valid names.
SectionPolygon builtin_rail_section(std::string_view name);

/// Discretisation options of the BEM.
struct SectionBemOptions {
  double elements_per_wavelength = 10;  ///< elements per acoustic wavelength (≥ 4)
  double max_element_length = 0.01;     ///< [m] upper bound of the element length at low frequency
  int chief_points = 8;                 ///< number of interior CHIEF points (0 disables CHIEF)
};

/// Normal velocity amplitude v_n [m/s] at a surface point with outward normal n.
using NormalVelocity = std::function<std::complex<double>(SectionPoint point, SectionPoint normal)>;

/// The surface solution at one frequency.
struct SectionRadiation {
  double frequency = 0;   ///< [Hz]
  double wavenumber = 0;  ///< k [rad/m]
  Air air;
  std::vector<SectionPoint> start, end;               ///< element end points [m]
  std::vector<SectionPoint> midpoint, normal;         ///< collocation points [m] and outward unit normals
  std::vector<double> length;                         ///< element lengths [m]
  std::vector<std::complex<double>> pressure;         ///< [Pa] surface pressure per element
  std::vector<std::complex<double>> normal_velocity;  ///< [m/s] v_n per element
  double power_per_length = 0;                        ///< W' [W/m]
  double perimeter = 0;                               ///< P [m]
  double efficiency = 0;                              ///< σ referred to ⟨v_n²⟩
  double translation_efficiency = 0;  ///< σ_V referred to ½|V|² (rigid-body translation only, else 0)
};

/// Solves the BEM for the normal velocity distribution v_n.
/// @throws InputError if the section is invalid (validate_section), frequency
/// is not finite and > 0, or the options are out of range.
SectionRadiation solve_section_radiation(const SectionPolygon& section, double frequency, const NormalVelocity& v_n,
                                         const Air& air = {}, const SectionBemOptions& options = {});

/// The rigid-body translation (V_y, V_z) [m/s]: v_n = n·V; also fills
/// translation_efficiency. @throws as above, and if V = 0.
SectionRadiation solve_section_translation(const SectionPolygon& section, double frequency, SectionPoint velocity,
                                           const Air& air = {}, const SectionBemOptions& options = {});

/// Pressure amplitude [Pa] at a point in the air from the surface solution.
/// @throws InputError if the point is inside the section or on its surface.
std::complex<double> section_field_pressure(const SectionPolygon& section, const SectionRadiation& solution,
                                            SectionPoint point);

}  // namespace raildyn::analysis
