#include "raildyn/track/support_law.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "raildyn/core/error.hpp"

namespace raildyn {

bool pad_is_nonlinear(const SupportModel& s) {
  return s.pad_model == PadModel::table || s.pad_model == PadModel::bilinear;
}

bool ballast_is_nonlinear(const SupportModel& s) { return s.ballast_gap.has_value(); }

namespace {

// Elastic force and slope of the table pad at compression d.
std::pair<double, double> table_force(const std::vector<std::array<double, 2>>& curve, double d) {
  // curve[0] = (0, 0); segment i spans [curve[i], curve[i+1]].
  const std::size_t n = curve.size();
  std::size_t i = 0;
  if (d > 0) {
    auto it = std::upper_bound(curve.begin(), curve.end(), d,
                               [](double v, const std::array<double, 2>& p) { return v < p[0]; });
    i = std::min<std::size_t>(static_cast<std::size_t>(it - curve.begin()), n - 1) - 1;
  }
  const auto& a = curve[i];
  const auto& b = curve[i + 1];
  const double slope = (b[1] - a[1]) / (b[0] - a[0]);
  return {a[1] + slope * (d - a[0]), slope};
}

}  // namespace

ElementForce pad_force_law(const SupportModel& s, double compression, double rate) {
  ElementForce f;
  f.damping = s.pad.damping;
  switch (s.pad_model) {
    case PadModel::kelvin:
      f.stiffness = s.pad.stiffness;
      f.force = s.pad.stiffness * compression;
      break;
    case PadModel::table: {
      const auto [force, slope] = table_force(s.pad_curve, compression);
      f.force = force;
      f.stiffness = slope;
      break;
    }
    case PadModel::bilinear: {
      const double over = compression - s.pad_knee;
      f.force = s.pad.stiffness * compression + (over > 0 ? (s.pad_upper_stiffness - s.pad.stiffness) * over : 0.0);
      f.stiffness = over > 0 ? s.pad_upper_stiffness : s.pad.stiffness;
      break;
    }
    case PadModel::three_parameter:
      throw std::logic_error("pad_force_law: the three-parameter pad's force depends on its internal DOF");
  }
  f.force += s.pad.damping * rate;
  return f;
}

ElementForce ballast_force_law(const SupportModel& s, double compression, double rate) {
  if (s.ballast_model != BallastModel::kelvin)
    throw std::logic_error("ballast_force_law: the four-parameter ballast's force depends on its internal DOF");
  ElementForce f;
  if (!s.ballast_gap) {
    f.force = s.ballast.stiffness * compression + s.ballast.damping * rate;
    f.stiffness = s.ballast.stiffness;
    f.damping = s.ballast.damping;
    return f;
  }
  const double over = compression - *s.ballast_gap;
  if (over <= 0) return f;
  const double force = s.ballast.stiffness * over + s.ballast.damping * rate;
  if (force <= 0) return f;  // separating faster than the ballast recovers: no tension
  f.force = force;
  f.stiffness = s.ballast.stiffness;
  f.damping = s.ballast.damping;
  return f;
}

void validate_support_law(const SupportModel& s, int i) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw InputError(what);
  };
  if (s.pad_model == PadModel::table) {
    const auto& c = s.pad_curve;
    require(c.size() >= 2, fmt::format("support {}: the table pad needs at least two (compression, force) points", i));
    require(c[0][0] == 0 && c[0][1] == 0,
            fmt::format("support {}: the pad table must start at compression 0 with force 0", i));
    for (std::size_t k = 1; k < c.size(); ++k)
      require(std::isfinite(c[k][0]) && std::isfinite(c[k][1]) && c[k][0] > c[k - 1][0] && c[k][1] > c[k - 1][1],
              fmt::format("support {}: pad table point {} (compression {} m, force {} N): compression and force "
                          "must both increase strictly",
                          i, k + 1, c[k][0], c[k][1]));
    const double first_slope = c[1][1] / c[1][0];
    require(std::abs(s.pad.stiffness - first_slope) <= 1e-12 * first_slope,
            fmt::format("support {}: the table pad's reference stiffness must be the table's first slope", i));
  } else {
    require(s.pad_curve.empty(), fmt::format("support {}: a pad table is only used by the table pad", i));
  }
  if (s.pad_model == PadModel::bilinear)
    require(s.pad_knee > 0 && std::isfinite(s.pad_knee) && s.pad_upper_stiffness > 0 &&
                std::isfinite(s.pad_upper_stiffness),
            fmt::format("support {}: the bilinear pad needs a knee compression > 0 and an upper stiffness > 0", i));
  else
    require(s.pad_knee == 0 && s.pad_upper_stiffness == 0,
            fmt::format("support {}: a knee and an upper stiffness are only used by the bilinear pad", i));
  if (s.ballast_gap) {
    require(*s.ballast_gap >= 0 && std::isfinite(*s.ballast_gap),
            fmt::format("support {}: the void's gap must be a finite length >= 0", i));
    require(s.ballast_model == BallastModel::kelvin,
            fmt::format("support {}: a voided sleeper needs the Kelvin ballast (model = \"kelvin\")", i));
  }
  require(s.bearing_area >= 0 && std::isfinite(s.bearing_area),
          fmt::format("support {}: the bearing area must be >= 0", i));
}

}  // namespace raildyn
