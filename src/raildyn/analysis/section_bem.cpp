#include "raildyn/analysis/section_bem.hpp"
#include "raildyn/analysis/section_bem_table.hpp"
#include "raildyn/core/error.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

namespace raildyn::analysis {

namespace {

using cd = std::complex<double>;
constexpr double kPi = std::numbers::pi;

double cross(SectionPoint a, SectionPoint b, SectionPoint c) {
  return (b.y - a.y) * (c.z - a.z) - (b.z - a.z) * (c.y - a.y);
}

double signed_area(const std::vector<SectionPoint>& v) {
  double s = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const SectionPoint& a = v[i];
    const SectionPoint& b = v[(i + 1) % v.size()];
    s += a.y * b.z - b.y * a.z;
  }
  return 0.5 * s;
}

/// Proper or touching intersection of segments ab and cd.
bool segments_intersect(SectionPoint a, SectionPoint b, SectionPoint c, SectionPoint d) {
  auto sgn = [](double x) { return (x > 0) - (x < 0); };
  const int d1 = sgn(cross(c, d, a)), d2 = sgn(cross(c, d, b)), d3 = sgn(cross(a, b, c)), d4 = sgn(cross(a, b, d));
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  auto on = [](SectionPoint p, SectionPoint q, SectionPoint r) {  // r on segment pq, given collinear
    return std::min(p.y, q.y) <= r.y && r.y <= std::max(p.y, q.y) && std::min(p.z, q.z) <= r.z &&
           r.z <= std::max(p.z, q.z);
  };
  return (d1 == 0 && on(c, d, a)) || (d2 == 0 && on(c, d, b)) || (d3 == 0 && on(a, b, c)) || (d4 == 0 && on(a, b, d));
}

/// Gauss–Legendre nodes/weights on [−1, 1], 8 points.
constexpr std::array<double, 8> kGx{-0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
                                    0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
constexpr std::array<double, 8> kGw{0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
                                    0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};

cd green(double k, double r) { return cd(0, 0.25) * hankel1(0, k * r); }

/// ∂G/∂n_y = −(i/4) k H_1(kr) (y − x)·n_y / r.
cd green_normal_derivative(double k, SectionPoint x, SectionPoint y, SectionPoint ny) {
  const double dy = y.y - x.y, dz = y.z - x.z, r = std::hypot(dy, dz);
  return cd(0, -0.25) * k * hankel1(1, k * r) * ((dy * ny.y + dz * ny.z) / r);
}

/// ∫ G ds and ∫ ∂G/∂n_y ds over the straight element [a, b] (normal n) for a
/// point x off the element; panels subdivide when x is near.
std::pair<cd, cd> element_integrals(double k, SectionPoint x, SectionPoint a, SectionPoint b, SectionPoint n,
                                    double len) {
  const SectionPoint mid{0.5 * (a.y + b.y), 0.5 * (a.z + b.z)};
  const double dist = std::hypot(x.y - mid.y, x.z - mid.z);
  const int panels = dist < 0.6 * len ? 16 : dist < 2 * len ? 4 : 1;
  cd g = 0, h = 0;
  for (int p = 0; p < panels; ++p) {
    for (std::size_t i = 0; i < kGx.size(); ++i) {
      const double t = (p + 0.5 * (1 + kGx[i])) / panels;
      const SectionPoint y{a.y + t * (b.y - a.y), a.z + t * (b.z - a.z)};
      const double w = kGw[i] * 0.5 * len / panels;
      const double r = std::hypot(y.y - x.y, y.z - x.z);
      g += w * green(k, r);
      h += w * green_normal_derivative(k, x, y, n);
    }
  }
  return {g, h};
}

/// ∫ G ds over the element containing its own midpoint: G = −ln(r)/(2π) + R(r)
/// with R smooth; the log part analytically, R by Gauss on each half.
cd self_integral(double k, double len) {
  const double half = 0.5 * len;
  const cd log_part = -(1.0 / kPi) * half * (std::log(half) - 1.0);
  cd regular = 0;
  for (std::size_t i = 0; i < kGx.size(); ++i) {
    const double r = 0.5 * half * (1 + kGx[i]);
    regular += kGw[i] * 0.5 * half * (green(k, r) + std::log(r) / (2 * kPi));
  }
  return log_part + 2.0 * regular;
}

void check_options(const SectionBemOptions& o) {
  if (!(std::isfinite(o.elements_per_wavelength) && o.elements_per_wavelength >= 4))
    throw InputError(fmt::format("section BEM: elements_per_wavelength = {} must be >= 4", o.elements_per_wavelength));
  if (!(std::isfinite(o.max_element_length) && o.max_element_length > 0))
    throw InputError(
        fmt::format("section BEM: max_element_length = {} must be finite and > 0 [m]", o.max_element_length));
  if (o.chief_points < 0) throw InputError(fmt::format("section BEM: chief_points = {} must be >= 0", o.chief_points));
}

double distance_to_boundary(const std::vector<SectionPoint>& v, SectionPoint p) {
  double best = INFINITY;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const SectionPoint a = v[i], b = v[(i + 1) % v.size()];
    const double ly = b.y - a.y, lz = b.z - a.z, l2 = ly * ly + lz * lz;
    const double t = std::clamp(((p.y - a.y) * ly + (p.z - a.z) * lz) / l2, 0.0, 1.0);
    best = std::min(best, std::hypot(p.y - a.y - t * ly, p.z - a.z - t * lz));
  }
  return best;
}

/// Interior CHIEF points: the interior nodes of an irregular (incommensurate)
/// grid over the bounding box that are at least 1/4 of the largest such
/// clearance from the boundary, taken with a stride so they spread out.
std::vector<SectionPoint> chief_points(const SectionPolygon& s, int count) {
  if (count == 0) return {};
  double y0 = INFINITY, y1 = -INFINITY, z0 = INFINITY, z1 = -INFINITY;
  for (const SectionPoint& p : s.vertices) {
    y0 = std::min(y0, p.y), y1 = std::max(y1, p.y), z0 = std::min(z0, p.z), z1 = std::max(z1, p.z);
  }
  std::vector<std::pair<SectionPoint, double>> cand;
  constexpr int n = 23;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      // Weyl-sequence offsets keep the points off symmetry lines (nodal lines of interior modes).
      const double u = (i + std::fmod(0.5 + 0.618034 * j, 1.0)) / n;
      const double w = (j + std::fmod(0.5 + 0.414214 * i, 1.0)) / n;
      const SectionPoint p{y0 + u * (y1 - y0), z0 + w * (z1 - z0)};
      if (section_contains(s, p)) cand.emplace_back(p, distance_to_boundary(s.vertices, p));
    }
  double dmax = 0;
  for (const auto& c : cand) dmax = std::max(dmax, c.second);
  std::vector<SectionPoint> good;
  for (const auto& c : cand)
    if (c.second >= 0.25 * dmax) good.push_back(c.first);
  std::vector<SectionPoint> out;
  const std::size_t want = std::min<std::size_t>(static_cast<std::size_t>(count), good.size());
  for (std::size_t i = 0; i < want; ++i) out.push_back(good[i * good.size() / want]);
  return out;
}

}  // namespace

void validate_section(const SectionPolygon& s) {
  const auto& v = s.vertices;
  if (v.size() < 3) throw InputError(fmt::format("section polygon: {} vertices, need >= 3", v.size()));
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!(std::isfinite(v[i].y) && std::isfinite(v[i].z)))
      throw InputError(fmt::format("section polygon: vertex {} = ({}, {}) is not finite", i + 1, v[i].y, v[i].z));
  for (std::size_t i = 0; i < v.size(); ++i) {
    const SectionPoint a = v[i], b = v[(i + 1) % v.size()];
    if (a.y == b.y && a.z == b.z)
      throw InputError(
          fmt::format("section polygon: vertices {} and {} coincide at ({}, {}) (the closing edge is "
                      "implied: do not repeat the first vertex)",
                      i + 1, (i + 1) % v.size() + 1, a.y, a.z));
  }
  const std::size_t n = v.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // neighbours share a vertex
      if (segments_intersect(v[i], v[(i + 1) % n], v[j], v[(j + 1) % n]))
        throw InputError(fmt::format("section polygon: edges {}-{} and {}-{} intersect (the polygon must be simple)",
                                     i + 1, (i + 1) % n + 1, j + 1, (j + 1) % n + 1));
    }
  if (!(std::abs(signed_area(v)) > 0)) throw InputError("section polygon: zero area");
}

double section_perimeter(const SectionPolygon& s) {
  double p = 0;
  for (std::size_t i = 0; i < s.vertices.size(); ++i) {
    const SectionPoint a = s.vertices[i], b = s.vertices[(i + 1) % s.vertices.size()];
    p += std::hypot(b.y - a.y, b.z - a.z);
  }
  return p;
}

double section_area(const SectionPolygon& s) { return std::abs(signed_area(s.vertices)); }

bool section_contains(const SectionPolygon& s, SectionPoint p) {
  bool inside = false;
  const auto& v = s.vertices;
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    if ((v[i].z > p.z) != (v[j].z > p.z) && p.y < (v[j].y - v[i].y) * (p.z - v[i].z) / (v[j].z - v[i].z) + v[i].y)
      inside = !inside;
  }
  return inside && distance_to_boundary(v, p) > 0;
}

SectionPolygon builtin_rail_section(std::string_view name) {
  // Right half (y ≥ 0) in mm from the foot edge upwards; mirrored for the left.
  std::vector<std::array<double, 2>> half;
  if (name == "UIC60") {
    // 60E1: height 172, foot 150 × 11.5 at the edge, foot top 1:4 to the web,
    // web 16.5, head 72 wide, 37.5 deep at the side, underside 1:4 to the web
    // (area 77.61 cm², nominal 76.70).
    half = {{75, 0}, {75, 11.5}, {8.25, 28.2}, {8.25, 127.6}, {36, 134.5}, {36, 172}};
  } else if (name == "UIC54") {
    // 54E1: height 159, foot 140 × 11 at the edge, 1:4 to the web, web 16,
    // head 70 wide, side depth 37.7 assumed (area 70.87 cm², nominal 69.77).
    half = {{70, 0}, {70, 11}, {8, 26.5}, {8, 114.55}, {35, 121.3}, {35, 159}};
  } else {
    throw InputError(
        fmt::format("unknown rail section '{}' (valid: UIC60, UIC54, or a polygon file)", std::string(name)));
  }
  SectionPolygon s;
  for (const auto& p : half) s.vertices.push_back({p[0] * 1e-3, p[1] * 1e-3});
  for (auto it = half.rbegin(); it != half.rend(); ++it) s.vertices.push_back({-(*it)[0] * 1e-3, (*it)[1] * 1e-3});
  return s;
}

SectionRadiation section_boundary_mesh(const SectionPolygon& section, double frequency, const NormalVelocity& v_n,
                                       const Air& air, const SectionBemOptions& options) {
  validate_section(section);
  check_options(options);
  if (!(std::isfinite(frequency) && frequency > 0))
    throw InputError(fmt::format("section BEM: frequency {} must be finite and > 0 [Hz]", frequency));
  SectionRadiation r;
  r.frequency = frequency;
  r.air = air;
  const double omega = 2 * kPi * frequency;
  const double k = omega / air.speed_of_sound;
  r.wavenumber = k;
  const double h_max = std::min(options.max_element_length, 2 * kPi / k / options.elements_per_wavelength);

  std::vector<SectionPoint> v = section.vertices;
  if (signed_area(v) < 0) std::reverse(v.begin(), v.end());
  for (std::size_t e = 0; e < v.size(); ++e) {
    const SectionPoint a = v[e], b = v[(e + 1) % v.size()];
    const double len = std::hypot(b.y - a.y, b.z - a.z);
    const int m = std::max(1, static_cast<int>(std::ceil(len / h_max)));
    const SectionPoint n{(b.z - a.z) / len, -(b.y - a.y) / len};  // outward for counter-clockwise
    for (int i = 0; i < m; ++i) {
      const double t0 = static_cast<double>(i) / m, t1 = static_cast<double>(i + 1) / m;
      const SectionPoint p0{a.y + t0 * (b.y - a.y), a.z + t0 * (b.z - a.z)};
      const SectionPoint p1{a.y + t1 * (b.y - a.y), a.z + t1 * (b.z - a.z)};
      r.start.push_back(p0);
      r.end.push_back(p1);
      r.midpoint.push_back({0.5 * (p0.y + p1.y), 0.5 * (p0.z + p1.z)});
      r.normal.push_back(n);
      r.length.push_back(len / m);
    }
  }
  const std::size_t ne = r.length.size();
  r.normal_velocity.resize(ne);
  for (std::size_t j = 0; j < ne; ++j) r.normal_velocity[j] = v_n(r.midpoint[j], r.normal[j]);

  return r;
}

void section_radiated_power(SectionRadiation& r) {
  const std::size_t ne = r.length.size();
  double power = 0, ms = 0, perimeter = 0;
  for (std::size_t j = 0; j < ne; ++j) {
    power += 0.5 * std::real(r.pressure[j] * std::conj(r.normal_velocity[j])) * r.length[j];
    ms += 0.5 * std::norm(r.normal_velocity[j]) * r.length[j];
    perimeter += r.length[j];
  }
  r.power_per_length = power;
  r.perimeter = perimeter;
  const double rc = r.air.density * r.air.speed_of_sound;
  r.efficiency = ms > 0 ? power / (rc * ms) : 0.0;
}

SectionRadiation solve_section_radiation(const SectionPolygon& section, double frequency, const NormalVelocity& v_n,
                                         const Air& air, const SectionBemOptions& options) {
  SectionRadiation r = section_boundary_mesh(section, frequency, v_n, air, options);
  const std::size_t ne = r.length.size();
  const double omega = 2 * kPi * frequency;
  const double k = r.wavenumber;
  const std::vector<SectionPoint> chief = chief_points(section, options.chief_points);
  const std::size_t rows = ne + chief.size();
  Eigen::MatrixXcd A(rows, ne);
  Eigen::VectorXcd rhs(rows);
  const cd iwr = cd(0, omega * air.density);
  for (std::size_t i = 0; i < rows; ++i) {
    const bool on_surface = i < ne;
    const SectionPoint x = on_surface ? r.midpoint[i] : chief[i - ne];
    cd b = 0;
    for (std::size_t j = 0; j < ne; ++j) {
      cd g, h;
      if (on_surface && i == j) {
        g = self_integral(k, r.length[j]);
        h = 0;  // (y − x) ⟂ n on the element itself
      } else {
        std::tie(g, h) = element_integrals(k, x, r.start[j], r.end[j], r.normal[j], r.length[j]);
      }
      A(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = (on_surface && i == j ? 0.5 : 0.0) - h;
      b -= g * iwr * r.normal_velocity[j];
    }
    rhs(static_cast<Eigen::Index>(i)) = b;
  }
  const Eigen::VectorXcd p = A.colPivHouseholderQr().solve(rhs);
  r.pressure.assign(p.data(), p.data() + p.size());

  section_radiated_power(r);
  return r;
}

SectionRadiation solve_section_translation(const SectionPolygon& section, double frequency, SectionPoint velocity,
                                           const Air& air, const SectionBemOptions& options) {
  if (!(std::isfinite(velocity.y) && std::isfinite(velocity.z)) || (velocity.y == 0 && velocity.z == 0))
    throw InputError(fmt::format("section BEM: translation velocity ({}, {}) must be finite and non-zero [m/s]",
                                 velocity.y, velocity.z));
  SectionRadiation r = solve_section_radiation(
      section, frequency, [&](SectionPoint, SectionPoint n) { return cd(n.y * velocity.y + n.z * velocity.z); }, air,
      options);
  const double v2 = velocity.y * velocity.y + velocity.z * velocity.z;
  r.translation_efficiency = r.power_per_length / (air.density * air.speed_of_sound * r.perimeter * 0.5 * v2);
  return r;
}

std::complex<double> section_field_pressure(const SectionPolygon& section, const SectionRadiation& s,
                                            SectionPoint point) {
  if (section_contains(section, point) || distance_to_boundary(section.vertices, point) == 0)
    throw InputError(
        fmt::format("section field point ({}, {}) m is inside the rail section or on its surface", point.y, point.z));
  const cd iwr = cd(0, 2 * kPi * s.frequency * s.air.density);
  cd p = 0;
  for (std::size_t j = 0; j < s.length.size(); ++j) {
    const auto [g, h] = element_integrals(s.wavenumber, point, s.start[j], s.end[j], s.normal[j], s.length[j]);
    p += s.pressure[j] * h - g * iwr * s.normal_velocity[j];
  }
  return p;
}

}  // namespace raildyn::analysis
