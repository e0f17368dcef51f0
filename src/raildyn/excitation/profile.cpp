#include "raildyn/excitation/profile.hpp"
#include "raildyn/core/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace raildyn {

MeasuredProfile::MeasuredProfile(std::vector<double> x, std::vector<double> depth, std::string name)
    : x_(std::move(x)), r_(std::move(depth)), name_(std::move(name)) {
  if (x_.size() != r_.size() || x_.size() < 2)
    throw InputError(
        fmt::format("measured profile: {} positions and {} depths; need the same number, "
                    "at least 2",
                    x_.size(), r_.size()));
  for (std::size_t i = 0; i < x_.size(); ++i) {
    if (!std::isfinite(x_[i]) || !std::isfinite(r_[i]))
      throw InputError(fmt::format("measured profile: sample {} is not finite", i));
    if (i > 0 && !(x_[i] > x_[i - 1]))
      throw InputError(
          fmt::format("measured profile: x must increase (sample {}: {} m after {} m)", i, x_[i], x_[i - 1]));
  }
  cumulative_.assign(x_.size(), 0.0);
  for (std::size_t i = 1; i < x_.size(); ++i)
    cumulative_[i] = cumulative_[i - 1] + 0.5 * (x_[i] - x_[i - 1]) * (r_[i] + r_[i - 1]);
}

double MeasuredProfile::depth(double x) const {
  if (!(x >= x_.front() && x <= x_.back())) return 0.0;
  // First sample > x; the segment is [i−1, i].
  std::size_t i = static_cast<std::size_t>(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin());
  if (i >= x_.size()) return r_.back();
  const double t = (x - x_[i - 1]) / (x_[i] - x_[i - 1]);
  return r_[i - 1] + t * (r_[i] - r_[i - 1]);
}

double MeasuredProfile::primitive(double x) const {
  if (x <= x_.front()) return 0.0;
  if (x >= x_.back()) return cumulative_.back();
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin());
  const double h = x - x_[i - 1];
  const double slope = (r_[i] - r_[i - 1]) / (x_[i] - x_[i - 1]);
  return cumulative_[i - 1] + h * (r_[i - 1] + 0.5 * slope * h);
}

double MeasuredProfile::integral(double a, double b) const { return primitive(b) - primitive(a); }

std::string MeasuredProfile::describe() const {
  return fmt::format("measured profile{}{}: {} samples, x = {} … {} m, linear interpolation", name_.empty() ? "" : " ",
                     name_, x_.size(), x_.front(), x_.back());
}

}  // namespace raildyn
