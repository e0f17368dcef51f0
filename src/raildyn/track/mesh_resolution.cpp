#include "raildyn/track/mesh_resolution.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace raildyn {

double rail_bending_wavelength(const TrackSpec& track, double f) {
  const RailSection& s = track.section;
  const double w2 = std::pow(2 * std::numbers::pi * f, 2);
  const double flex = track.rail_model == RailModel::timoshenko ? 1.0 / s.shear_stiffness : 0.0;  // 1/κGA
  const double a = s.bending_stiffness, b = -w2 * (s.rotary_inertia + s.bending_stiffness * s.mass_per_length * flex),
               c = -s.mass_per_length * w2 + s.rotary_inertia * s.mass_per_length * w2 * w2 * flex;
  const double k2 = (-b + std::sqrt(b * b - 4 * a * c)) / (2 * a);  // the larger root: propagating (k² > 0)
  return 2 * std::numbers::pi / std::sqrt(k2);
}

MeshResolution mesh_resolution(const TrackSpec& track, double f_max) {
  // From the mesh segments alone: assembling a Track for every trial
  // elements_per_bay made a large valid case take seconds to load (found by fuzzing).
  const RailMeshSegments mesh(track);
  MeshResolution r;
  r.f_max = f_max;
  r.element = mesh.longest_element(track.elements_per_bay);
  r.wavelength = rail_bending_wavelength(track, f_max);
  r.per_wave = r.wavelength / r.element;
  if (r.accurate()) return r;
  // Highest frequency with enough elements per wavelength (the wavelength falls with f).
  auto f_limit = [&](double need) {
    double lo = 0, hi = f_max;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (mid > 0 && rail_bending_wavelength(track, mid) / r.element < need ? hi : lo) = mid;
    }
    return lo;
  };
  // Smallest elements_per_bay that gives `need` elements per wavelength at f_max.
  auto epb_for = [&](double need) {
    // start a little below the estimate ℓ ∝ 1/elements_per_bay
    int epb =
        std::clamp(static_cast<int>(0.8 * track.elements_per_bay * need / r.per_wave), track.elements_per_bay, 1000);
    auto enough = [&] { return r.wavelength / mesh.longest_element(epb) >= need; };
    while (epb < 1000 && !enough()) ++epb;
    return enough() ? epb : 1001;  // 1001: not even the largest allowed mesh
  };
  r.elements_per_bay_good = epb_for(kGoodElementsPerWavelength);
  if (!r.resolved()) r.elements_per_bay_min = epb_for(kMinElementsPerWavelength);
  r.f_good = f_limit(kGoodElementsPerWavelength);
  r.f_min = f_limit(kMinElementsPerWavelength);
  return r;
}

}  // namespace raildyn
