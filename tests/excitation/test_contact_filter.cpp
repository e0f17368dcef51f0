// The contact filter (raildyn/excitation/contact_filter.hpp): a moving average
// of length b multiplies a sinusoid of wavelength λ by sin(πb/λ)/(πb/λ).

#include "raildyn/excitation/contact_filter.hpp"

#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "raildyn/excitation/corrugation.hpp"
#include "raildyn/excitation/profile.hpp"
#include "raildyn/excitation/roughness.hpp"
#include "raildyn/excitation/wheel_flat.hpp"

namespace raildyn {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(ContactFilter, SinusoidIsAttenuatedBySinc) {
  const double a = 10e-6;
  for (double lambda : {0.03, 0.05, 0.08}) {
    auto c = std::make_shared<Corrugation>(lambda, a, 0.0, 10.0);
    // b/λ from 0.1 to 1.7: gain 0.98 … −0.17 (phase reversal beyond b = λ), 0 at b = λ.
    for (double ratio : {0.1, 0.25, 0.5, 0.9, 1.0, 1.3, 1.7}) {
      const double b = ratio * lambda;
      const MovingAverage f(c, b);
      const double gain = std::sin(kPi * b / lambda) / (kPi * b / lambda);
      EXPECT_NEAR(moving_average_gain(lambda, b), gain, 1e-15);
      for (double x : {3.0, 4.123, 5.5, 7.77})
        EXPECT_NEAR(f.depth(x), gain * c->depth(x), 1e-12 * a) << "λ " << lambda << " b/λ " << ratio << " x " << x;
    }
  }
  EXPECT_EQ(moving_average_gain(0.05, 0.0), 1.0);
}

TEST(ContactFilter, MeanOverTheWindowAtTheEnds) {
  // Near the start of a corrugation the filter averages r over [x − b/2, x + b/2] including the zero part.
  auto c = std::make_shared<Corrugation>(0.05, 1e-5, 1.0, 2.0);
  const double b = 0.012;
  const MovingAverage f(c, b);
  const double x = 1.0 + 0.002;  // window [0.996, 1.008]
  const double k = 2 * kPi / 0.05;
  const double mean = 1e-5 * (1 - std::cos(k * 0.008)) / k / b;
  EXPECT_NEAR(f.depth(x), mean, 1e-18);
  EXPECT_EQ(f.depth(1.0 - b), 0.0);
}

TEST(ContactFilter, ProfileFilterIsExactForPiecewiseLinearData) {
  // A linear ramp is unchanged by a centred moving average away from its ends.
  const MeasuredProfile p({0.0, 1.0, 2.0, 3.0}, {0.0, 1e-4, 2e-4, 3e-4});
  auto ptr = std::make_shared<MeasuredProfile>(p);
  const MovingAverage f(ptr, 0.2);
  for (double x : {0.5, 1.0, 1.33, 2.8}) EXPECT_NEAR(f.depth(x), p.depth(x), 1e-18) << x;
  // A triangle: the average over the peak is below it by b·slope/4.
  auto tri = std::make_shared<MeasuredProfile>(std::vector<double>{0.0, 1.0, 2.0}, std::vector<double>{0.0, 1e-3, 0.0});
  const MovingAverage g(tri, 0.4);
  EXPECT_NEAR(g.depth(1.0), 1e-3 - 0.4 * 1e-3 / 4, 1e-18);
}

TEST(ContactFilter, CosineDipIntegralIsExact) {
  auto dip = std::make_shared<CosineDip>(1e-4, 0.04, 30.0);
  EXPECT_NEAR(dip->integral(29.0, 31.0), 0.5 * 1e-4 * 0.04, 1e-20);  // the mean depth A/2 over L
  const MovingAverage f(dip, 0.04);
  // b = L centred on the dip: exactly the mean A/2.
  EXPECT_NEAR(f.depth(30.02), 0.5e-4, 1e-18);
  // Wavelength L component: the dip's centre filtered by b: A/2 + (A/2) sinc(πb/L).
  const MovingAverage g(dip, 0.01);
  EXPECT_NEAR(g.depth(30.02), 0.5e-4 * (1 + moving_average_gain(0.04, 0.01)),
              1e-15);  // round-off of the primitive at x = 30 m
}

TEST(ContactFilter, RoughnessComponentsAreScaledBySinc) {
  const std::vector<RoughnessComponent> comps{{20.0, 1e-6, 0.3}, {80.0, 2e-6, 1.1}, {200.0, 1e-6, 2.0}};
  const double b = 0.01;
  const Roughness raw(comps, 0, 5, 0, 5), filt(comps, 0, 5, 0, 5, b);
  for (std::size_t i = 0; i < comps.size(); ++i)
    EXPECT_NEAR(filt.components()[i].amplitude, comps[i].amplitude * moving_average_gain(1 / comps[i].wavenumber, b),
                1e-20);
  // And the tabulated filtered profile is that of the scaled sum.
  for (double x : {1.0, 2.345, 4.2}) EXPECT_NEAR(filt.depth(x), roughness_sum(filt.components(), x), 1e-10);
}

TEST(ContactFilter, RejectsWhatCannotBeFiltered) {
  auto flat = std::make_shared<WheelFlat>(WheelFlat::rounded(0.1, 1e-3, 0.44, 0));
  EXPECT_THROW(MovingAverage(flat, 0.01), raildyn::InputError);
  auto c = std::make_shared<Corrugation>(0.05, 1e-5, 1.0, 2.0);
  EXPECT_THROW(MovingAverage(c, 0.0), raildyn::InputError);
  EXPECT_THROW(MovingAverage(nullptr, 0.01), raildyn::InputError);
}

}  // namespace
}  // namespace raildyn
