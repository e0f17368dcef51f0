#include "raildyn/track/track.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/track/support_law.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace raildyn {

std::vector<SupportSpec> uniform_supports(int bays, double spacing, const SupportSpec& support) {
  std::vector<SupportSpec> s(static_cast<std::size_t>(std::max(bays, 0)), support);
  for (int i = 0; i < bays; ++i) s[i].position = (i + 0.5) * spacing;
  return s;
}

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError(what);
}

void validate(const TrackSpec& s) {
  require(s.length > 0, fmt::format("track length {} m must be > 0", s.length));
  require(s.section.bending_stiffness > 0, "rail bending stiffness EI must be > 0");
  require(s.section.mass_per_length > 0, "rail mass per length must be > 0");
  require(s.section.rotary_inertia >= 0, "rail rotary inertia must be >= 0");
  if (s.rail_model == RailModel::timoshenko)
    require(s.section.shear_stiffness > 0, "Timoshenko rail needs shear stiffness kGA > 0");
  require(s.elements_per_bay >= 1, "elements per bay must be >= 1");
  require(!s.supports.empty(), "the track needs at least one support");
  double prev = 0;
  for (std::size_t i = 0; i < s.supports.size(); ++i) {
    const SupportSpec& p = s.supports[i];
    require((i == 0 && p.position > 0) || p.position >= prev + 1e-3,
            fmt::format("support {} at x = {} m: supports must be inside the rail, sorted and at least 1 mm apart", i,
                        p.position));
    prev = p.position;
    require(p.pad.stiffness > 0 && p.pad.damping >= 0, fmt::format("support {}: pad needs k > 0, c >= 0", i));
    if (p.pad_model == PadModel::three_parameter)
      require(p.pad_series_stiffness > 0 && std::isfinite(p.pad_series_stiffness),
              fmt::format("support {}: the three-parameter pad needs a finite series stiffness k_p1 > 0", i));
    else
      require(p.pad_series_stiffness == 0,
              fmt::format("support {}: a pad series stiffness is only used by the three-parameter pad", i));
    if (p.ballast_model == BallastModel::four_parameter)
      require(p.ballast_lower.stiffness > 0 && std::isfinite(p.ballast_lower.stiffness) && p.ballast_lower.damping >= 0,
              fmt::format("support {}: the four-parameter ballast needs a second Kelvin set with k > 0, c >= 0", i));
    else
      require(p.ballast_lower.stiffness == 0 && p.ballast_lower.damping == 0,
              fmt::format("support {}: a second ballast Kelvin set is only used by the four-parameter ballast", i));
    validate_support_law(p, static_cast<int>(i));
    require(p.sleeper_mass > 0, fmt::format("support {}: sleeper mass must be > 0", i));
    require(p.ballast.stiffness >= 0 && p.ballast.damping >= 0,
            fmt::format("support {}: ballast needs k >= 0 (0: no ballast, the sleeper hangs on its pad), c >= 0", i));
    require(p.ballast_mass >= 0, fmt::format("support {}: ballast mass must be >= 0", i));
    if (p.ballast_mass > 0)
      require(p.subgrade.stiffness > 0 && p.subgrade.damping >= 0,
              fmt::format("support {}: subgrade needs k > 0, c >= 0", i));
    require(p.ballast_shear.stiffness >= 0 && p.ballast_shear.damping >= 0,
            fmt::format("support {}: ballast shear needs k >= 0, c >= 0", i));
    if (p.ballast_shear.stiffness > 0 || p.ballast_shear.damping > 0)
      require(p.ballast_mass > 0, fmt::format("support {}: ballast shear coupling needs a ballast mass", i));
  }
  require(prev < s.length, "the last support must lie inside the rail");
}

/// Adds a Kelvin element between DOFs a and b (−1 = ground).
void add_kelvin(std::vector<Eigen::Triplet<double>>& k, std::vector<Eigen::Triplet<double>>& c, int a, int b,
                const Kelvin& e) {
  auto put = [](std::vector<Eigen::Triplet<double>>& t, int i, int j, double v) {
    if (v == 0) return;
    if (i >= 0) t.emplace_back(i, i, v);
    if (j >= 0) t.emplace_back(j, j, v);
    if (i >= 0 && j >= 0) {
      t.emplace_back(i, j, -v);
      t.emplace_back(j, i, -v);
    }
  };
  put(k, a, b, e.stiffness);
  put(c, a, b, e.damping);
}

}  // namespace

std::complex<double> pad_dynamic_stiffness(const SupportSpec& s, double omega) {
  const std::complex<double> parallel(s.pad.stiffness, omega * s.pad.damping);
  if (s.pad_model == PadModel::kelvin) return parallel;
  const double k1 = s.pad_series_stiffness;
  return k1 * parallel / (k1 + parallel);
}

std::complex<double> ballast_dynamic_stiffness(const SupportSpec& s, double omega) {
  const std::complex<double> upper(s.ballast.stiffness, omega * s.ballast.damping);
  if (s.ballast_model == BallastModel::kelvin) return upper;
  const std::complex<double> lower(s.ballast_lower.stiffness, omega * s.ballast_lower.damping);
  return upper * lower / (upper + lower);
}

std::complex<double> support_dynamic_stiffness(const SupportSpec& s, double omega) {
  std::complex<double> below = ballast_dynamic_stiffness(s, omega);  // sleeper to ground …
  if (s.ballast_mass > 0) {                                          // … or through the ballast mass
    const std::complex<double> mass_on_subgrade =
        std::complex<double>(s.subgrade.stiffness - omega * omega * s.ballast_mass, omega * s.subgrade.damping);
    below = below * mass_on_subgrade / (below + mass_on_subgrade);
  }
  const std::complex<double> sleeper = below - omega * omega * s.sleeper_mass;
  const std::complex<double> pad = pad_dynamic_stiffness(s, omega);
  return pad * sleeper / (pad + sleeper);
}

double pad_static_stiffness(const SupportSpec& s) { return pad_dynamic_stiffness(s, 0.0).real(); }
double ballast_static_stiffness(const SupportSpec& s) { return ballast_dynamic_stiffness(s, 0.0).real(); }

namespace {

// Key points of the mesh (rail ends, supports, extra nodes more than 1 mm from
// another key point), the typical spacing, and which key points are supports.
struct MeshKeys {
  std::vector<double> x;
  std::vector<char> is_support;
  double spacing = 0;
};

MeshKeys mesh_keys(const TrackSpec& spec) {
  const auto& sup = spec.supports;
  MeshKeys k;
  k.spacing = sup.empty() ? spec.length : spec.length / static_cast<double>(sup.size());
  if (sup.size() > 1) k.spacing = (sup.back().position - sup.front().position) / static_cast<double>(sup.size() - 1);
  std::vector<double>& keys = k.x;
  keys.push_back(0.0);
  for (const auto& p : sup) keys.push_back(p.position);
  keys.push_back(spec.length);
  for (double x : spec.extra_nodes) {  // nodes closer than 1 mm to a key point are not added
    if (!(x > 0 && x < spec.length)) continue;
    auto it = std::lower_bound(keys.begin(), keys.end(), x);
    const bool near = (it != keys.end() && *it - x < 1e-3) || (it != keys.begin() && x - *(it - 1) < 1e-3);
    if (!near) keys.insert(it, x);
  }
  k.is_support.assign(keys.size(), 0);
  for (std::size_t i = 0, s = 0; i < keys.size() && s < sup.size(); ++i)
    if (keys[i] == sup[s].position) {
      k.is_support[i] = 1;
      ++s;
    }
  return k;
}

int segment_elements(int elements_per_bay, double segment, double spacing) {
  return std::max(1, static_cast<int>(std::lround(elements_per_bay * segment / spacing)));
}

}  // namespace

std::vector<double> rail_mesh_nodes(const TrackSpec& spec, std::vector<int>* node_of_support) {
  const MeshKeys k = mesh_keys(spec);
  std::vector<double> x{0.0};
  if (node_of_support) node_of_support->clear();
  for (std::size_t i = 0; i + 1 < k.x.size(); ++i) {
    const double a = k.x[i], b = k.x[i + 1];
    const int n = segment_elements(spec.elements_per_bay, b - a, k.spacing);
    for (int e = 1; e <= n; ++e) x.push_back(e == n ? b : a + (b - a) * e / n);
    if (node_of_support && k.is_support[i + 1]) node_of_support->push_back(static_cast<int>(x.size()) - 1);
  }
  return x;
}

RailMeshSegments::RailMeshSegments(const TrackSpec& spec) {
  const MeshKeys k = mesh_keys(spec);
  spacing_ = k.spacing;
  for (std::size_t i = 0; i + 1 < k.x.size(); ++i) lengths_.push_back(k.x[i + 1] - k.x[i]);
}

double RailMeshSegments::longest_element(int elements_per_bay) const {
  double longest = 0;
  for (double l : lengths_) longest = std::max(longest, l / segment_elements(elements_per_bay, l, spacing_));
  return longest;
}

Track::Track(const TrackSpec& spec) : spec_(spec) {
  validate(spec_);
  const auto& sup = spec_.supports;
  RailSection section = spec_.section;
  if (spec_.rail_model == RailModel::euler_bernoulli) section.shear_stiffness = 0;
  section_ = section;

  std::vector<int>& node_of_support = node_of_support_;
  x_ = rail_mesh_nodes(spec_, &node_of_support);

  // DOF numbering along x (banded matrices): node w, θ, then the sleeper and
  // ballast mass of a support at that node.
  const int nn = static_cast<int>(x_.size());
  w_dof_.assign(nn, -1);
  theta_dof_.assign(nn, -1);
  sleeper_dof_.assign(sup.size(), -1);
  ballast_dof_.assign(sup.size(), -1);
  pad_node_dof_.assign(sup.size(), -1);
  ballast_node_dof_.assign(sup.size(), -1);
  int next = 0;
  std::size_t si = 0;
  for (int i = 0; i < nn; ++i) {
    const RailEnd end = i == 0 ? spec_.left_end : (i == nn - 1 ? spec_.right_end : RailEnd::free);
    const bool edge = i == 0 || i == nn - 1;
    if (!(edge && end != RailEnd::free)) w_dof_[i] = next++;
    if (!(edge && end == RailEnd::clamped)) theta_dof_[i] = next++;
    while (si < sup.size() && node_of_support[si] == i) {  // top-down: pad node, sleeper, ballast node, mass
      if (sup[si].pad_model == PadModel::three_parameter) pad_node_dof_[si] = next++;
      sleeper_dof_[si] = next++;
      if (sup[si].ballast_model == BallastModel::four_parameter) ballast_node_dof_[si] = next++;
      if (sup[si].ballast_mass > 0) ballast_dof_[si] = next++;
      ++si;
    }
  }
  n_dofs_ = next;
  massless_ =
      static_cast<int>(std::count_if(pad_node_dof_.begin(), pad_node_dof_.end(), [](int d) { return d >= 0; }) +
                       std::count_if(ballast_node_dof_.begin(), ballast_node_dof_.end(), [](int d) { return d >= 0; }));

  std::vector<Eigen::Triplet<double>> tm, tc, tk;
  phi_.resize(nn - 1);
  for (int e = 0; e + 1 < nn; ++e) {
    const double l = x_[e + 1] - x_[e];
    phi_[e] = shear_parameter(section, l);
    flex_.push_back(beam_node2_flexibility(section, l));
    const BeamElementMatrices m = beam_element_matrices(section, l);
    const int d[4] = {w_dof_[e], theta_dof_[e], w_dof_[e + 1], theta_dof_[e + 1]};
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        if (d[i] >= 0 && d[j] >= 0) {
          tk.emplace_back(d[i], d[j], m.stiffness(i, j));
          tm.emplace_back(d[i], d[j], m.mass(i, j));
        }
  }
  for (std::size_t i = 0; i < sup.size(); ++i) {
    const SupportSpec& p = sup[i];
    const int rail = w_dof_[node_of_support[i]];
    if (pad_node_dof_[i] >= 0) {  // rail –[k_p1]– pad node –[k_p2 ‖ c_p]– sleeper
      add_kelvin(tk, tc, rail, pad_node_dof_[i], Kelvin{p.pad_series_stiffness, 0.0});
      add_kelvin(tk, tc, pad_node_dof_[i], sleeper_dof_[i], p.pad);
    } else {
      add_kelvin(tk, tc, rail, sleeper_dof_[i], p.pad);
    }
    tm.emplace_back(sleeper_dof_[i], sleeper_dof_[i], p.sleeper_mass);
    if (ballast_node_dof_[i] >= 0) {  // sleeper –[k_b1 ‖ c_b1]– ballast node –[k_b2 ‖ c_b2]– ground / ballast mass
      add_kelvin(tk, tc, sleeper_dof_[i], ballast_node_dof_[i], p.ballast);
      add_kelvin(tk, tc, ballast_node_dof_[i], ballast_dof_[i], p.ballast_lower);
    } else {
      add_kelvin(tk, tc, sleeper_dof_[i], ballast_dof_[i], p.ballast);
    }
    if (ballast_dof_[i] >= 0) {
      tm.emplace_back(ballast_dof_[i], ballast_dof_[i], p.ballast_mass);
      add_kelvin(tk, tc, ballast_dof_[i], -1, p.subgrade);
      if (i + 1 < sup.size() && ballast_dof_[i + 1] >= 0)  // shear to the next ballast block
        add_kelvin(tk, tc, ballast_dof_[i], ballast_dof_[i + 1], p.ballast_shear);
    }
  }
  M_.resize(n_dofs_, n_dofs_);
  C_.resize(n_dofs_, n_dofs_);
  K_.resize(n_dofs_, n_dofs_);
  M_.setFromTriplets(tm.begin(), tm.end());
  C_.setFromTriplets(tc.begin(), tc.end());
  K_.setFromTriplets(tk.begin(), tk.end());
}

RailInterpolation Track::rail_at(double x) const {
  const double len = spec_.length;
  if (!(x >= 0.0 && x <= len)) throw std::out_of_range(fmt::format("x = {} m is outside the rail [0, {}] m", x, len));
  // Element e spans [x_e, x_{e+1}]; pick the last node ≤ x.
  auto it = std::upper_bound(x_.begin(), x_.end(), x);
  int e = static_cast<int>(it - x_.begin()) - 1;
  e = std::clamp(e, 0, elements() - 1);
  const double l = x_[e + 1] - x_[e];
  const BeamShape n = beam_shape((x - x_[e]) / l, l, phi_[e]);
  RailInterpolation p;
  p.element = e;
  p.dofs << w_dof_[e], theta_dof_[e], w_dof_[e + 1], theta_dof_[e + 1];
  p.w = n.w;
  p.xi = (x - x_[e]) / l;
  for (int k = 0; k < 4; ++k)
    if (p.dofs[k] < 0) p.w[k] = 0;
  return p;
}

double Track::rail_value(const Eigen::VectorXd& u, const RailInterpolation& p) const {
  double s = 0;
  for (int k = 0; k < 4; ++k)
    if (p.dofs[k] >= 0) s += p.w[k] * u[p.dofs[k]];
  return s;
}

double Track::bubble(const RailInterpolation& r, const RailInterpolation& f) const {
  if (r.element != f.element || r.element < 0) return 0.0;
  const int e = r.element;
  return beam_bubble_green(section_, x_[e + 1] - x_[e], r.xi, f.xi, flex_[e]);
}

int Track::nearest_support(double x) const {
  const auto& s = spec_.supports;
  int best = 0;
  for (int i = 1; i < static_cast<int>(s.size()); ++i)
    if (std::abs(s[i].position - x) < std::abs(s[best].position - x)) best = i;
  return best;
}

}  // namespace raildyn
