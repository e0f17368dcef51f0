// Rail mesh resolution (track/mesh_resolution.hpp): the bending wavelength of
// the free rail against the closed form, and the limits the readers report
// (elements per wavelength, the elements_per_bay that would do, the highest
// frequency the mesh resolves).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "raildyn/track/mesh_resolution.hpp"

namespace raildyn {
namespace {

constexpr double kPi = std::numbers::pi;

TrackSpec euler_track(int elements_per_bay) {
  TrackSpec t;
  t.rail_model = RailModel::euler_bernoulli;
  t.section = RailSection{6.4e6, 60.0, 0.0, 0.0};
  t.length = 60 * 0.6;
  SupportSpec s;
  s.pad = {1.2e8, 0};
  s.sleeper_mass = 120;
  s.ballast = {1e8, 0};
  t.supports = uniform_supports(60, 0.6, s);
  t.elements_per_bay = elements_per_bay;
  return t;
}

TEST(MeshResolution, EulerWavelengthIsTheClosedForm) {
  // Euler–Bernoulli beam without rotary inertia: EI k⁴ = m ω², λ = 2π/k.
  const TrackSpec t = euler_track(6);
  for (double f : {10.0, 300.0, 5000.0}) {
    const double w = 2 * kPi * f;
    const double k = std::pow(60.0 * w * w / 6.4e6, 0.25);
    EXPECT_NEAR(rail_bending_wavelength(t, f), 2 * kPi / k, 1e-12 * (2 * kPi / k)) << f << " Hz";
  }
}

TEST(MeshResolution, TimoshenkoWavelengthIsShorterThanEulers) {
  TrackSpec t = euler_track(6);
  const double euler = rail_bending_wavelength(t, 2000);
  t.rail_model = RailModel::timoshenko;
  t.section = RailSection{6.4e6, 60.0, 5.0e8, 0.24};
  EXPECT_LT(rail_bending_wavelength(t, 2000), euler);  // shear flexibility and rotary inertia slow the wave
}

TEST(MeshResolution, ReportsElementsPerWavelengthAndWhatWouldResolveIt) {
  const TrackSpec t = euler_track(6);  // elements of 0.1 m
  const MeshResolution low = mesh_resolution(t, 100);
  EXPECT_NEAR(low.element, 0.1, 1e-12);
  EXPECT_NEAR(low.per_wave, rail_bending_wavelength(t, 100) / 0.1, 1e-9);
  EXPECT_TRUE(low.accurate());
  EXPECT_EQ(low.elements_per_bay_good, 0);  // only computed when needed

  const double f_max = 6000;  // λ ≈ 0.52 m: ≈ 5 elements
  const MeshResolution r = mesh_resolution(t, f_max);
  ASSERT_FALSE(r.accurate());
  ASSERT_TRUE(r.resolved());
  EXPECT_EQ(r.elements_per_bay_min, 0);
  // The smallest elements_per_bay with 6 per wavelength at f_max.
  EXPECT_GE(mesh_resolution(euler_track(r.elements_per_bay_good), f_max).per_wave, kGoodElementsPerWavelength);
  EXPECT_LT(mesh_resolution(euler_track(r.elements_per_bay_good - 1), f_max).per_wave, kGoodElementsPerWavelength);
  // The highest frequency with 6 elements per wavelength on this mesh; the
  // one with 4 is searched up to f_max only (f_max itself, resolved).
  EXPECT_NEAR(rail_bending_wavelength(t, r.f_good) / r.element, kGoodElementsPerWavelength, 1e-9);
  EXPECT_NEAR(r.f_min, f_max, 1e-9 * f_max);

  const MeshResolution bad = mesh_resolution(t, 20000);  // λ ≈ 0.28 m: < 4 elements
  EXPECT_FALSE(bad.resolved());
  EXPECT_GE(mesh_resolution(euler_track(bad.elements_per_bay_min), 20000).per_wave, kMinElementsPerWavelength);
  EXPECT_LT(mesh_resolution(euler_track(bad.elements_per_bay_min - 1), 20000).per_wave, kMinElementsPerWavelength);
  EXPECT_NEAR(rail_bending_wavelength(t, bad.f_min) / bad.element, kMinElementsPerWavelength, 1e-9);
  // Beyond the largest allowed mesh (1000 elements per bay): 1001.
  EXPECT_EQ(mesh_resolution(t, 1e12).elements_per_bay_min, 1001);
}

}  // namespace
}  // namespace raildyn
