#include "raildyn/solver/moving_irregularity.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "raildyn/core/error.hpp"
#include "raildyn/core/parallel.hpp"
#include "raildyn/solver/frequency_response.hpp"
#include "raildyn/solver/periodic_track.hpp"

namespace raildyn {

namespace {

using Complex = std::complex<double>;

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError(what);
}

}  // namespace

Eigen::MatrixXcd rigid_wheel_receptance(const std::vector<double>& masses, double omega) {
  require(std::isfinite(omega) && omega > 0,
          fmt::format("rigid wheel receptance: omega = {} rad/s must be > 0 (a free mass has no static receptance)",
                      omega));
  const auto n = static_cast<Eigen::Index>(masses.size());
  Eigen::MatrixXcd g = Eigen::MatrixXcd::Zero(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double m = masses[static_cast<std::size_t>(j)];
    require(std::isfinite(m) && m > 0, fmt::format("rigid wheel receptance: wheel mass {} kg must be > 0", m));
    g(j, j) = -1.0 / (m * omega * omega);
  }
  return g;
}

Eigen::VectorXcd roughness_at_wheels(const std::vector<double>& x, double speed, double omega) {
  require(std::isfinite(speed) && speed > 0, fmt::format("moving irregularity: speed {} m/s must be > 0", speed));
  require(!x.empty(), "moving irregularity: no wheels");
  Eigen::VectorXcd r(static_cast<Eigen::Index>(x.size()));
  for (std::size_t j = 0; j < x.size(); ++j) {
    const double tau = (x[0] - x[j]) / speed;  // delay behind wheel 1 [s]
    r[static_cast<Eigen::Index>(j)] = std::polar(1.0, -omega * tau);
  }
  return r;
}

Eigen::VectorXcd contact_forces(const Eigen::MatrixXcd& wheel, const Eigen::MatrixXcd& rail,
                                const Eigen::VectorXd& hertz_stiffness, const Eigen::VectorXcd& roughness) {
  const Eigen::Index n = hertz_stiffness.size();
  require(wheel.rows() == n && wheel.cols() == n && rail.rows() == n && rail.cols() == n && roughness.size() == n,
          fmt::format("moving irregularity: {} wheels but G_w {}x{}, G_r {}x{}, r of size {}", n, wheel.rows(),
                      wheel.cols(), rail.rows(), rail.cols(), roughness.size()));
  Eigen::MatrixXcd a = wheel + rail;
  for (Eigen::Index j = 0; j < n; ++j) {
    require(std::isfinite(hertz_stiffness[j]) && hertz_stiffness[j] > 0,
            fmt::format("moving irregularity: Hertz stiffness {} N/m must be > 0", hertz_stiffness[j]));
    a(j, j) += 1.0 / hertz_stiffness[j];
  }
  const Eigen::FullPivLU<Eigen::MatrixXcd> lu(a);
  if (!lu.isInvertible()) throw NumericalError("moving irregularity: singular wheel-rail compliance matrix");
  return -lu.solve(roughness);
}

Eigen::VectorXcd single_wheel_contact_forces(const Eigen::MatrixXcd& wheel, const Eigen::MatrixXcd& rail,
                                             const Eigen::VectorXd& hertz_stiffness) {
  const Eigen::Index n = hertz_stiffness.size();
  require(wheel.rows() == n && wheel.cols() == n && rail.rows() == n && rail.cols() == n,
          fmt::format("moving irregularity: {} wheels but G_w {}x{}, G_r {}x{}", n, wheel.rows(), wheel.cols(),
                      rail.rows(), rail.cols()));
  Eigen::VectorXcd p(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    require(std::isfinite(hertz_stiffness[j]) && hertz_stiffness[j] > 0,
            fmt::format("moving irregularity: Hertz stiffness {} N/m must be > 0", hertz_stiffness[j]));
    const Complex c = wheel(j, j) + rail(j, j) + 1.0 / hertz_stiffness[j];
    if (c == Complex(0, 0)) throw NumericalError("moving irregularity: zero single-wheel compliance");
    p[j] = -1.0 / c;
  }
  return p;
}

std::vector<Eigen::MatrixXcd> rail_receptance_matrices(const TrackSpec& track, RailRepresentation rail,
                                                       const std::vector<double>& x, const std::vector<double>& f,
                                                       int threads, const std::vector<int>& rails) {
  require(threads >= 1, fmt::format("rail receptance matrices: threads = {} must be >= 1", threads));
  for (double xi : x) require(std::isfinite(xi), "rail receptance matrices: positions must be finite");
  for (double fi : f)
    require(std::isfinite(fi) && fi >= 0, fmt::format("rail receptance matrices: frequency {} Hz must be >= 0", fi));
  const auto n = static_cast<Eigen::Index>(x.size());
  if (rail == RailRepresentation::finite) {
    TrackSpec spec = track;
    for (double xi : x) {
      if (!(xi >= 0 && xi <= track.length))
        throw std::out_of_range(
            fmt::format("rail receptance matrices: x = {} m is off the rail [0, {}] m", xi, track.length));
      if (xi > 0 && xi < track.length) spec.extra_nodes.push_back(xi);  // exact nodal values
    }
    const Track t(spec);
    std::vector<TrackPoint> p;
    for (std::size_t i = 0; i < x.size(); ++i) p.push_back(TrackPoint{x[i], rails.empty() ? 0 : rails[i]});
    std::vector<Eigen::MatrixXcd> a = track_point_receptances(t, p, p, f, threads);
    // track_receptances: a(i, j) = response at x[j] per force at x[i]; G[j][i] is its transpose.
    for (auto& m : a) m.transposeInPlace();
    return a;
  }
  const PeriodicTrack periodic(periodic_cell(track));
  const double x0 = track.supports.front().position;  // the periodic track has its sleepers at x = j L
  std::vector<double> xr;
  for (double xi : x) xr.push_back(xi - x0);
  std::vector<Eigen::MatrixXcd> out(f.size(), Eigen::MatrixXcd::Zero(n, n));
  // Each frequency is solved on its own (PeriodicTrack::receptances refills
  // and refactorises the region per frequency), so chunks change nothing.
  parallel_chunks(f.size(), 8, threads, [&](std::size_t begin, std::size_t end) {
    const std::vector<double> fc(f.begin() + static_cast<std::ptrdiff_t>(begin),
                                 f.begin() + static_cast<std::ptrdiff_t>(end));
    for (Eigen::Index k = 0; k < n; ++k) {
      const Eigen::MatrixXcd col = periodic.receptances(xr[static_cast<std::size_t>(k)], xr, fc);  // rows: f
      for (std::size_t i = 0; i < fc.size(); ++i)
        for (Eigen::Index j = 0; j < n; ++j) out[begin + i](j, k) = col(static_cast<Eigen::Index>(i), j);
    }
  });
  return out;
}

Complex MovingIrregularityResult::own(std::size_t k, int j) const {
  const double w = 2 * std::numbers::pi * f.at(k);
  return force.at(k)[j] * std::polar(1.0, w * delay.at(static_cast<std::size_t>(j)));  // ÷ e^{−iωτ_j}
}

MovingIrregularityResult moving_irregularity(const TrackSpec& track, const MovingIrregularitySpec& spec,
                                             const WheelReceptance& wheel, const std::vector<double>& f, int threads) {
  const std::size_t n = spec.x.size();
  require(n >= 1, "moving irregularity: no wheels");
  require(spec.hertz_stiffness.size() == n,
          fmt::format("moving irregularity: {} wheels but {} Hertz stiffnesses", n, spec.hertz_stiffness.size()));
  require(std::isfinite(spec.speed) && spec.speed > 0,
          fmt::format("moving irregularity: speed {} m/s must be > 0", spec.speed));
  for (double fi : f)
    require(std::isfinite(fi) && fi > 0, fmt::format("moving irregularity: frequency {} Hz must be > 0", fi));
  require(static_cast<bool>(wheel), "moving irregularity: no wheel receptance");
  const Eigen::VectorXd kh =
      Eigen::Map<const Eigen::VectorXd>(spec.hertz_stiffness.data(), static_cast<Eigen::Index>(n));

  MovingIrregularityResult out;
  out.f = f;
  out.rail = rail_receptance_matrices(track, spec.rail, spec.x, f, threads, spec.rails);
  out.wheel.resize(f.size());
  out.force.resize(f.size());
  out.single.resize(f.size());
  out.delay.resize(n);
  for (std::size_t j = 0; j < n; ++j) out.delay[j] = (spec.x[0] - spec.x[j]) / spec.speed;
  parallel_chunks(f.size(), 64, threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      const double w = 2 * std::numbers::pi * f[k];
      out.wheel[k] = wheel(w);
      out.force[k] = contact_forces(out.wheel[k], out.rail[k], kh, roughness_at_wheels(spec.x, spec.speed, w));
      out.single[k] = single_wheel_contact_forces(out.wheel[k], out.rail[k], kh);
    }
  });
  return out;
}

}  // namespace raildyn
