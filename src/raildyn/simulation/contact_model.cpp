#include "raildyn/simulation/contact_model.hpp"

#include <fmt/format.h>

#include <cmath>

#include "raildyn/core/error.hpp"

namespace raildyn {

double contact_patch_length(const ContactSpec& k, double load) {
  if (k.zhai_wheel_radius == 0 && k.geometry.wheel_curvature_x > 0 && k.geometry.rail_curvature_y > 0)
    return hertz_contact_length(k.geometry, k.wheel_material, k.rail_material, load);
  const double e_star = hertz_contact_modulus(k.wheel_material, k.rail_material);
  const double radius = std::pow(3 * k.coefficient / (4 * e_star), 2);
  return 2 * std::sqrt(radius * hertz_compression(k.coefficient, load));
}

DistributedContact distributed_contact(double hertz_coefficient, double patch_length, double static_load, int springs,
                                       double span) {
  if (!(springs >= 3 && springs % 2 == 1))
    throw InputError(fmt::format("distributed contact: {} springs; give an odd number >= 3", springs));
  if (!(hertz_coefficient > 0 && patch_length > 0 && static_load > 0 && std::isfinite(span) && span > 0))
    throw InputError("distributed contact: C_H, the patch length, the static load and the span must be > 0");
  DistributedContact d;
  const double a0 = 0.5 * patch_length, delta0 = hertz_compression(hertz_coefficient, static_load);
  d.curvature_radius = a0 * a0 / delta0;
  d.spacing = span / (springs - 1);
  const double per_length = 0.75 * hertz_coefficient / std::sqrt(d.curvature_radius);  // c [N/m²]
  for (int k = 0; k < springs; ++k) {
    const double xi = (k - 0.5 * (springs - 1)) * d.spacing;
    d.position.push_back(xi);
    d.spring.push_back({ContactLaw::linear, 0.0, per_length * d.spacing, xi * xi / d.curvature_radius});
  }
  return d;
}

double distributed_force(const DistributedContact& d, double compression) {
  double p = 0;
  for (const ContactSpring& s : d.spring) p += contact_force(s, compression).force;
  return p;
}

}  // namespace raildyn
