#pragma once
// Helpers shared by the signal-analysis tests (tests/analysis): deterministic
// test signals and checks of the raildyn::InputError messages.

#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <cstddef>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace raildyn::testing {

/// The message of the raildyn::InputError that `fn()` throws, or a note that none was thrown.
template <class Fn>
std::string message_of(Fn&& fn) {
  try {
    fn();
  } catch (const raildyn::InputError& e) {
    return e.what();
  }
  return "(no raildyn::InputError thrown)";
}

/// Expects `f()` to throw raildyn::InputError whose message contains `text`.
template <class F>
void expect_throw_with(F&& f, const std::string& text) {
  try {
    f();
    ADD_FAILURE() << "expected raildyn::InputError containing: " << text;
  } catch (const raildyn::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

/// Deterministic Gaussian white noise of standard deviation sigma.
inline std::vector<double> white_noise(std::size_t n, double sigma, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, sigma);
  std::vector<double> x(n);
  for (double& v : x) v = normal(rng);
  return x;
}

}  // namespace raildyn::testing
