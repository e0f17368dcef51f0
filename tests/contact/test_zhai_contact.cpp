// Zhai's empirical contact constant G(R) (seed 001 Eq. 1) and its Hertz coefficient.
#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <cmath>
#include <stdexcept>

#include "raildyn/contact/hertz.hpp"

namespace raildyn {
namespace {

TEST(ZhaiContact, ConstantFollowsZhaisFormula) {
  // G = 4.57 R^-0.149 × 1e-8 m/N^(2/3); R = 0.43 m: 0.43^-0.149 = 1.13401 → G = 5.1824e-8.
  EXPECT_NEAR(zhai_contact_constant(0.43), 5.1824e-8, 1e-4 * 5.18e-8);
  EXPECT_DOUBLE_EQ(zhai_contact_constant(1.0), 4.57e-8);
}

TEST(ZhaiContact, CoefficientIsGToTheMinusThreeHalves) {
  const double g = zhai_contact_constant(0.43);
  const double ch = zhai_hertz_coefficient(0.43);
  EXPECT_NEAR(ch, std::pow(g, -1.5), 1e-12 * ch);
  EXPECT_NEAR(ch, 8.4763e10, 1e-4 * ch);
  // P = (δ/G)^{3/2}  ⇔  δ = G P^{2/3}: the Hertz law with C_H reproduces Zhai's law.
  for (double p : {1e3, 110e3, 227e3}) {
    const double delta = g * std::cbrt(p * p);
    EXPECT_NEAR(hertz_force(ch, delta).force, p, 1e-9 * p);
    EXPECT_NEAR(hertz_compression(ch, p), delta, 1e-12);
  }
}

TEST(ZhaiContact, RejectsNonPositiveRadius) {
  EXPECT_THROW(zhai_contact_constant(0.0), raildyn::InputError);
  EXPECT_THROW(zhai_hertz_coefficient(-0.43), raildyn::InputError);
}

}  // namespace
}  // namespace raildyn
