#pragma once
/// @file
/// The moving-irregularity model of N wheels on one rail in the frequency
/// domain (seed 004, Eqs. 1–15, generalised to N wheels; docs/theory.md §10).
///
/// The wheels stand still at fixed rail positions x_j; the roughness r(x) is
/// drawn between wheels and rail at the vehicle speed V (in the direction
/// opposite to the travel, −x), so a roughness feature reaches wheel j later
/// than the reference wheel 1 by τ_j = (x_1 − x_j)/V (a trailing wheel,
/// x_j < x_1, sees it later, τ_j > 0). For a harmonic roughness
/// r_1 e^{iωt} under wheel 1 [m], wheel j sees
///
///     r_j = r_1 e^{−iω τ_j},   τ_j = (x_1 − x_j)/V.
///
/// Linearised contact about the static load P0_j: ΔP_j = k_H,j δ_j with
/// k_H,j = 1.5 C_H^{2/3} P0_j^{1/3} (contact/hertz.hpp) and the compression
/// δ_j = z_j − w(x_j) − r_j (docs/theory.md §2: displacements positive
/// downwards, r > 0 = material missing, opening the contact). The contact
/// force pushes the rail down (w = G_r ΔP) and the wheels up (z = −G_w ΔP), so
///
///     (G_w + G_r + diag(1/k_H)) ΔP = −r,       ΔP = −(G_w + G_r + diag(1/k_H))⁻¹ r,
///
/// with G_r(ω)[j][k] = w(x_j)/F(x_k) the rail receptance between the wheel
/// positions [m/N] (finite FE track or infinite periodic track) and G_w(ω) the
/// receptance matrix of the vehicle's contact points [m/N] (for a rigid wheel
/// mass M: G_w = −1/(M ω²)). The single-wheel result (wheel j alone on the
/// rail, every other wheel lifted off) is ΔP_j/r_j = −1/(G_w,jj + G_r,jj + 1/k_H,j).
/// Units: ΔP/r in N/m, frequencies in Hz, ω = 2πf.

#include <Eigen/Dense>
#include <complex>
#include <functional>
#include <string>
#include <vector>

#include "raildyn/track/track.hpp"

namespace raildyn {

/// Which rail the wheels stand on.
enum class RailRepresentation {
  finite,   ///< the finite FE track of the TrackSpec (its ends as given)
  infinite  ///< the infinite periodic track continuing it (solver/periodic_track.hpp)
};

/// Input names ([freq] rail, docs/input.md), in the order they are listed.
template <>
struct EnumNames<RailRepresentation> {
  static constexpr std::array<NamedValue<RailRepresentation>, 2> table{
      {{RailRepresentation::infinite, "infinite"}, {RailRepresentation::finite, "finite"}}};
};

/// Receptance matrix of the vehicle's contact points at ω [rad/s] (> 0), N×N
/// [m/N]: z_j = Σ_k G_w[j][k] F_k for downward forces F_k on the contact
/// points. Must be safe to call from several threads at once.
using WheelReceptance = std::function<Eigen::MatrixXcd(double omega)>;

/// Rigid wheel masses M_j [kg] (> 0): G_w = diag(−1/(M_j ω²)) (seed 004 Eq. 9).
/// Throws InputError for a non-positive mass or ω ≤ 0.
Eigen::MatrixXcd rigid_wheel_receptance(const std::vector<double>& masses, double omega);

/// Roughness under each wheel per unit roughness under wheel 1 at ω [rad/s]:
/// e^{−iω (x_1 − x_j)/V}. x: wheel positions [m] (x[0] = wheel 1), V > 0 [m/s].
Eigen::VectorXcd roughness_at_wheels(const std::vector<double>& x, double speed, double omega);

/// ΔP = −(G_w + G_r + diag(1/k_H))⁻¹ r [N per m of roughness]. Throws
/// InputError for mismatched sizes or k_H ≤ 0, NumericalError if
/// the matrix is singular.
Eigen::VectorXcd contact_forces(const Eigen::MatrixXcd& wheel, const Eigen::MatrixXcd& rail,
                                const Eigen::VectorXd& hertz_stiffness, const Eigen::VectorXcd& roughness);

/// Each wheel alone: ΔP_j/r_j = −1/(G_w,jj + G_r,jj + 1/k_H,j) [N/m].
Eigen::VectorXcd single_wheel_contact_forces(const Eigen::MatrixXcd& wheel, const Eigen::MatrixXcd& rail,
                                             const Eigen::VectorXd& hertz_stiffness);

/// G_r(2π f_k) at the positions x [m] (rail coordinates of `track`), N×N per
/// frequency, G[j][k] = w(x_j)/F(x_k) [m/N], not symmetrised (reciprocity holds
/// to round-off). finite: the FE track of `track` with a rail node added at
/// every x inside the rail (frequency_response.hpp, one LU per frequency for
/// all positions); x must lie on the rail. infinite: the periodic track
/// continuing `track` (its sleepers keep their positions; any x), one solve per
/// position and frequency. `threads` ≥ 1 workers share the frequencies; every
/// frequency is computed on its own, so the result is bit-identical for any
/// thread count. Throws InputError (bad thread count, frequency
/// < 0, non-periodic track for infinite), std::out_of_range (x off the finite
/// rail), NumericalError.
std::vector<Eigen::MatrixXcd> rail_receptance_matrices(const TrackSpec& track, RailRepresentation rail,
                                                       const std::vector<double>& x, const std::vector<double>& f,
                                                       int threads = 1, const std::vector<int>& rails = {});

/// The wheels of the model.
struct MovingIrregularitySpec {
  std::vector<double> x;                ///< wheel positions on the rail [m]; x[0] = reference wheel 1
  double speed = 0;                     ///< V [m/s], > 0
  std::vector<double> hertz_stiffness;  ///< k_H,j [N/m], > 0
  RailRepresentation rail = RailRepresentation::infinite;
  /// The rail of each wheel (0 left or the only rail, 1 right; empty: all on
  /// rail 0). Two rails need the finite track. The roughness is the same
  /// under every wheel (correlated rails).
  std::vector<int> rails;
};

/// Results per frequency (index k ↔ f[k]).
struct MovingIrregularityResult {
  std::vector<double> f;                 ///< [Hz]
  std::vector<Eigen::MatrixXcd> rail;    ///< G_r [m/N]
  std::vector<Eigen::MatrixXcd> wheel;   ///< G_w [m/N]
  std::vector<Eigen::VectorXcd> force;   ///< ΔP_j / r_1 [N/m] (per unit roughness under wheel 1)
  std::vector<Eigen::VectorXcd> single;  ///< ΔP_j / r_j of wheel j alone [N/m]
  std::vector<double> delay;             ///< τ_j = (x_1 − x_j)/V [s], per wheel
  /// ΔP_j / r_j [N/m]: the coupled force per unit roughness under wheel j itself.
  std::complex<double> own(std::size_t k, int j) const;
};

/// Solves the model at the frequencies f [Hz] (all > 0): G_r from
/// rail_receptance_matrices (threads), G_w from `wheel` (N×N), r from
/// roughness_at_wheels. Throws InputError for sizes that do not
/// match, V ≤ 0, k_H ≤ 0, f ≤ 0; NumericalError.
MovingIrregularityResult moving_irregularity(const TrackSpec& track, const MovingIrregularitySpec& spec,
                                             const WheelReceptance& wheel, const std::vector<double>& f,
                                             int threads = 1);

}  // namespace raildyn
