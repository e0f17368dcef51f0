#pragma once
/// @file
/// The wheel's geometric filter over the deformed rail (issue 18 §2;
/// docs/theory.md §3.11): where a wheel whose centre follows the envelope of
/// its circle (contact_filter = "wheel", excitation/wheel_envelope.hpp)
/// touches the rail when the rail is displaced.
///
/// The wheel touches where the running surface, lowered by the rail's
/// deflection w (downwards), is highest against its circle:
///
///     s* = argmin_{|s − x| ≤ w_f} [ r(s) + lift(s − x) + w(s) ],   lift(d) = R − √(R² − d²),
///
/// r the rail surface's depth (irregularities, "no rail" in the gaps), x the
/// wheel centre. On continuous rail the beam's deflection is smooth on the
/// wheel's scale (its curvature, ≈ β² w ~ 10⁻³ /m, is far below 1/R ≈ 2 /m),
/// so within one continuous piece of rail s* stays the rigid profile's to
/// O(R w') and the envelope to O(R w'²); across a joint gap the two free rail
/// ends deflect independently, by different amounts, and that decides on
/// which rail end the wheel rests. So: the rigid-profile contact s_p of each
/// piece of rail in the window (WheelEnvelope::pieces), and the piece with the
/// least r(s_p) + lift(s_p − x) + w(s_p). Where no gap cuts the window there
/// is one piece, s* is the rigid profile's and the result is the rigid
/// filter's bit for bit.
///
/// w is taken from a given track state (the solver passes the last step's:
/// the choice lags one step; the compression itself uses the new state at
/// s*), with the local static deflection of a loaded element (Track::bubble)
/// under the given wheel forces.

#include <Eigen/Dense>
#include <vector>

#include "raildyn/solver/coupled_model.hpp"
#include "raildyn/track/track.hpp"

namespace raildyn {

/// The contact chosen over the deformed rail.
struct ContactChoice {
  double x = 0;      ///< global x where the wheel touches, s* [m]
  double extra = 0;  ///< r(s*) + lift(s* − x) − r_w(x) ≥ 0 [m]: the depth to add to the model's irregularity (r_w)
};

/// Wheel j of m with its centre at global x: s* over the rail displaced by
/// the track state u, with the wheel forces `force` [N] acting at `at` (one
/// per wheel, the points they loaded u with). A wheel without the filter, or
/// whose window no gap cuts: {m.contact_x(j, x), 0}.
ContactChoice deformed_contact(const CoupledModel& m, int j, double x, const Eigen::VectorXd& u,
                               const std::vector<RailInterpolation>& at, const Eigen::VectorXd& force);

/// Whether some wheel of m has the wheel filter on a rail with a joint gap
/// (where deformed_contact can differ from the rigid filter).
bool has_deformed_contact(const CoupledModel& m);

}  // namespace raildyn
