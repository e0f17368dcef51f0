#pragma once
/// @file
/// Physical quantities with units, as written by engineers in the TOML input
/// ("120 MN/m", "25 kN s/m", "100 km/h", "9.3e10 N/m^1.5"). Everything is
/// converted to SI at the input edge; the rest of raildyn works in plain SI
/// doubles and never sees a unit string.
///
/// Unit expression grammar (after the number):
///   expression := [group] ( '/' group )*
///   group      := factor ( ( ' ' | '*' ) factor )*
///   factor     := symbol [ '^' exponent ]     (exponent: e.g. 2, -1, 1.5)
///             |  '1'                          (only as the whole numerator, "1/s")
/// Every group after a '/' is in the denominator: "kN s/m" = kN*s/m,
/// "m/s/s" = m/s^2. A symbol is a unit (m, g, s, N, Pa, Hz, J, W, rad, h,
/// min, t) optionally preceded by an SI prefix (G, M, k, c, m, u or µ, n);
/// the whole token is tried as a unit first, so "min" is a minute and "mm"
/// a millimetre. h, min and t take no prefix.

#include <stdexcept>
#include <string>
#include <string_view>

namespace raildyn {

/// Physical dimension as exponents of mass [kg], length [m], time [s].
/// Exponents may be fractional (N/m^1.5 -> mass 1, length -0.5, time -2).
struct Dimension {
  double mass = 0, length = 0, time = 0;
  /// Equal if every exponent agrees to within 1e-9 (absolute).
  bool operator==(const Dimension&) const;
};

/// Common dimensions of the vehicle-track model.
namespace dim {
inline constexpr Dimension dimensionless{0, 0, 0};              ///< [1], also rad
inline constexpr Dimension mass{1, 0, 0};                       ///< [kg]
inline constexpr Dimension length{0, 1, 0};                     ///< [m]
inline constexpr Dimension time{0, 0, 1};                       ///< [s]
inline constexpr Dimension velocity{0, 1, -1};                  ///< [m/s]
inline constexpr Dimension acceleration{0, 1, -2};              ///< [m/s^2]
inline constexpr Dimension force{1, 1, -2};                     ///< [N]
inline constexpr Dimension stiffness{1, 0, -2};                 ///< [N/m] = kg s^-2
inline constexpr Dimension damping{1, 0, -1};                   ///< [N s/m] = kg s^-1
inline constexpr Dimension mass_per_length{1, -1, 0};           ///< [kg/m]
inline constexpr Dimension bending_stiffness{1, 3, -2};         ///< [N m^2] (EI)
inline constexpr Dimension rotary_inertia_per_length{1, 1, 0};  ///< [kg m] (rho I)
inline constexpr Dimension pressure{1, -1, -2};                 ///< [Pa] (also E, G)
inline constexpr Dimension frequency{0, 0, -1};                 ///< [Hz] = 1/s
inline constexpr Dimension hertz_coefficient{1, -0.5, -2};      ///< [N/m^1.5]
inline constexpr Dimension inertia{1, 2, 0};                    ///< [kg m^2]
inline constexpr Dimension curvature{0, -1, 0};                 ///< [1/m]
inline constexpr Dimension rotational_stiffness{1, 2, -2};      ///< [N m/rad] = kg m^2 s^-2
inline constexpr Dimension rotational_damping{1, 2, -1};        ///< [N m s/rad] = kg m^2 s^-1
}  // namespace dim

/// A value in SI units together with its dimension.
struct Quantity {
  double value = 0;  ///< in SI: kg, m, s and their products
  Dimension dim;
};

/// A quantity string that cannot be parsed. The message is complete and
/// user-facing: it quotes the input, says what was wrong and what is valid,
/// e.g. `"12 apples": unknown unit 'apples' (known units: ...)`.
class UnitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parses "<number> <unit expression>" (see the grammar above) or a bare
/// number (dimensionless) and converts it to SI: "100 km/h" -> 27.78 [m/s].
/// Surrounding whitespace is ignored; the space between number and unit is
/// optional ("40mm"). The number uses C++ floating-point syntax (an optional
/// sign, "2e-5"); inf and nan are rejected.
/// @throws UnitError on empty input, a missing or malformed number, unknown
///         units, bad exponents or a malformed expression ("kN//m", "m^").
Quantity parse_quantity(std::string_view text);

/// SI unit of a dimension for messages, e.g. stiffness -> "N/m",
/// force -> "N", velocity -> "m/s", dimensionless -> "1". Unnamed
/// dimensions fall back to "kg^a m^b s^c" (zero exponents omitted).
std::string si_unit(const Dimension&);

/// Name of a known dimension ("stiffness", "damping", "length",
/// "mass per length", ...) or "" if it is not one of raildyn::dim.
std::string dimension_name(const Dimension&);

}  // namespace raildyn
