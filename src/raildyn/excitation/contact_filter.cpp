#include "raildyn/excitation/contact_filter.hpp"
#include "raildyn/core/error.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace raildyn {

double moving_average_gain(double wavelength, double length) {
  const double z = std::numbers::pi * length / wavelength;
  return std::abs(z) < 1e-8 ? 1.0 - z * z / 6.0 : std::sin(z) / z;
}

MovingAverage::MovingAverage(std::shared_ptr<const Irregularity> base, double length)
    : base_(std::move(base)), length_(length) {
  if (!base_) throw InputError("contact filter: no irregularity to filter");
  if (!(std::isfinite(length) && length > 0))
    throw InputError(fmt::format("contact filter: length {} m must be finite and > 0", length));
  if (!base_->integrable()) throw InputError("contact filter: not available for " + base_->describe());
}

double MovingAverage::depth(double x) const { return base_->integral(x - 0.5 * length_, x + 0.5 * length_) / length_; }

std::string MovingAverage::describe() const {
  return fmt::format("{}; contact filter: moving average over {:.6g} m", base_->describe(), length_);
}

}  // namespace raildyn
