#include "raildyn/solver/hammer_test.hpp"

#include <Eigen/SparseCholesky>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "raildyn/analysis/fft.hpp"
#include "raildyn/core/error.hpp"

namespace raildyn {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError("simulated_hammer_test: " + what);
}

/// a₀ of a structure at rest (u = v = 0) under the load f: M_rr a_r = f_r on
/// the DOFs with mass; a DOF without mass (a massless internal node of a
/// visco-elastic support, zero row and column of M) gets a = 0. With γ = ½ its
/// acceleration never enters u or v (v₁ = 2(u₁ − u₀)/Δt − v₀ and a₅ = 0), so
/// any value is consistent; the load must not act on it.
Eigen::VectorXd initial_acceleration(const Eigen::SparseMatrix<double>& M, const Eigen::VectorXd& f) {
  const Eigen::Index n = M.rows();
  std::vector<int> index(static_cast<std::size_t>(n), -1);
  std::vector<Eigen::Index> massive;
  for (Eigen::Index i = 0; i < n; ++i)
    if (M.coeff(i, i) > 0) {
      index[static_cast<std::size_t>(i)] = static_cast<int>(massive.size());
      massive.push_back(i);
    } else if (f[i] != 0) {
      throw NumericalError("simulated_hammer_test: the force acts on a DOF without mass");
    }
  const auto m = static_cast<Eigen::Index>(massive.size());
  std::vector<Eigen::Triplet<double>> t;
  for (int j = 0; j < M.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(M, j); it; ++it) {
      const int r = index[static_cast<std::size_t>(it.row())], c = index[static_cast<std::size_t>(it.col())];
      if (r >= 0 && c >= 0) t.emplace_back(r, c, it.value());
    }
  Eigen::SparseMatrix<double> Mrr(m, m);
  Mrr.setFromTriplets(t.begin(), t.end());
  Eigen::VectorXd fr(m);
  for (Eigen::Index k = 0; k < m; ++k) fr[k] = f[massive[static_cast<std::size_t>(k)]];
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> ldlt(Mrr);
  if (ldlt.info() != Eigen::Success) throw NumericalError("simulated_hammer_test: M could not be factorised");
  const Eigen::VectorXd ar = ldlt.solve(fr);
  Eigen::VectorXd a = Eigen::VectorXd::Zero(n);
  for (Eigen::Index k = 0; k < m; ++k) a[massive[static_cast<std::size_t>(k)]] = ar[k];
  return a;
}

}  // namespace

HammerTestResult simulated_hammer_test(const Track& track, double x_force, std::vector<double> x_sensors,
                                       const HammerOptions& o) {
  const double dt = o.time_step;
  require(std::isfinite(dt) && dt > 0, "time_step " + std::to_string(dt) + " must be > 0 [s]");
  require(std::isfinite(o.duration) && o.duration >= dt,
          "duration " + std::to_string(o.duration) + " must be >= time_step [s]");
  require(std::isfinite(o.window_decay) && o.window_decay >= 0,
          "window_decay " + std::to_string(o.window_decay) + " must be >= 0 [s] (0 = no window)");
  require(std::isfinite(o.valid_fraction) && o.valid_fraction > 0 && o.valid_fraction < 1,
          "valid_fraction must be in (0, 1)");
  require(!x_sensors.empty(), "no sensor given");
  const auto steps = static_cast<std::size_t>(std::llround(o.duration / dt));
  const std::size_t samples = steps + 1;

  // Force histories (one per hit).
  std::vector<std::vector<double>> hits = o.force_histories;
  if (hits.empty()) {
    require(std::isfinite(o.pulse_duration) && o.pulse_duration > 0, "pulse_duration must be > 0 [s]");
    require(std::isfinite(o.peak_force) && o.peak_force != 0, "peak_force must be finite and != 0 [N]");
    std::vector<double> f(samples, 0.0);
    for (std::size_t n = 0; n < samples; ++n) {
      const double t = static_cast<double>(n) * dt;
      if (t > o.pulse_duration) break;
      f[n] = o.peak_force * std::sin(std::numbers::pi * t / o.pulse_duration);
    }
    hits.push_back(std::move(f));
  }
  for (std::size_t h = 0; h < hits.size(); ++h) {
    require(!hits[h].empty() && hits[h].size() <= samples,
            "force history " + std::to_string(h) +
                " must have 1 ... duration/time_step + 1 = " + std::to_string(samples) + " samples");
    for (double v : hits[h]) require(std::isfinite(v), "force history " + std::to_string(h) + " is not finite");
    hits[h].resize(samples, 0.0);
  }

  const RailInterpolation pf = track.rail_at(x_force);
  std::vector<RailInterpolation> ps;
  std::vector<double> bubble;
  for (double x : x_sensors) {
    ps.push_back(track.rail_at(x));
    bubble.push_back(track.bubble(ps.back(), pf));
  }
  const std::size_t ns = ps.size();
  const int n = track.dofs();
  Eigen::VectorXd load = Eigen::VectorXd::Zero(n);  // N(x_force)
  for (int k = 0; k < 4; ++k)
    if (pf.dofs[k] >= 0) load[pf.dofs[k]] += pf.w[k];

  // Newmark, β = 1/4, γ = 1/2 (docs/theory.md §6).
  const double beta = 0.25, gamma = 0.5;
  const double a0 = 1 / (beta * dt * dt), a1 = gamma / (beta * dt), a2 = 1 / (beta * dt), a3 = 1 / (2 * beta) - 1,
               a4 = gamma / beta - 1, a5 = dt * (gamma / beta - 2) / 2;
  const auto& M = track.mass();
  const auto& C = track.damping();
  const auto& K = track.stiffness();
  const Eigen::SparseMatrix<double> Kh = K + a1 * C + a0 * M;
  // DOFs are numbered along x: the matrix is banded and natural ordering has no fill beyond the band.
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> kh(Kh);
  if (kh.info() != Eigen::Success) throw NumericalError("simulated_hammer_test: K^ could not be factorised");

  HammerTestResult r;
  r.time_step = dt;
  r.fft_length = analysis::fast_size(samples);
  const std::size_t nf = r.fft_length / 2 + 1;
  r.frequency.resize(nf);
  for (std::size_t k = 0; k < nf; ++k)
    r.frequency[k] = static_cast<double>(k) / (static_cast<double>(r.fft_length) * dt);

  std::vector<double> window(samples, 1.0);
  if (o.window_decay > 0)
    for (std::size_t i = 0; i < samples; ++i) window[i] = std::exp(-static_cast<double>(i) * dt / o.window_decay);

  auto spectrum = [&](const std::vector<double>& x) {
    std::vector<double> in(r.fft_length, 0.0);
    for (std::size_t i = 0; i < samples; ++i) in[i] = x[i] * window[i] * dt;
    std::vector<std::complex<double>> out = analysis::rfft(in);  // FFTW, n/2 + 1 bins
    out.resize(nf);
    return out;
  };

  std::vector<std::vector<std::complex<double>>> cross(ns, std::vector<std::complex<double>>(nf, 0.0));
  std::vector<double> auto_f(nf, 0.0);
  Eigen::VectorXd u(n), v(n), a(n), u1(n), rhs(n);
  for (std::size_t h = 0; h < hits.size(); ++h) {
    const std::vector<double>& F = hits[h];
    std::vector<std::vector<double>> disp(ns, std::vector<double>(samples)), acc(ns, std::vector<double>(samples));
    u.setZero();
    v.setZero();
    a.setZero();
    if (F[0] != 0) a = initial_acceleration(M, load * F[0]);
    auto record = [&](std::size_t i) {
      for (std::size_t s = 0; s < ns; ++s) {
        disp[s][i] = track.rail_value(u, ps[s]) + bubble[s] * F[i];
        acc[s][i] = track.rail_value(a, ps[s]);
      }
    };
    record(0);
    for (std::size_t i = 1; i < samples; ++i) {
      rhs.noalias() = M * (a0 * u + a2 * v + a3 * a);
      rhs.noalias() += C * (a1 * u + a4 * v + a5 * a);
      rhs += load * F[i];
      u1 = kh.solve(rhs);
      const Eigen::VectorXd a_new = a0 * (u1 - u) - a2 * v - a3 * a;
      v += dt * ((1 - gamma) * a + gamma * a_new);
      a = a_new;
      u = u1;
      record(i);
    }
    if (!u.allFinite()) throw NumericalError("simulated_hammer_test: the response is not finite");

    const auto Ff = spectrum(F);
    for (std::size_t k = 0; k < nf; ++k) auto_f[k] += std::norm(Ff[k]);
    for (std::size_t s = 0; s < ns; ++s) {
      const auto Uf = spectrum(disp[s]);
      for (std::size_t k = 0; k < nf; ++k) cross[s][k] += std::conj(Ff[k]) * Uf[k];
    }
    if (h == 0) {
      r.force_spectrum = Ff;
      r.force = F;
      r.displacement = std::move(disp);
      r.acceleration = std::move(acc);
    }
  }

  r.force_power.resize(nf);
  for (std::size_t k = 0; k < nf; ++k) r.force_power[k] = auto_f[k] / static_cast<double>(hits.size());
  r.frf.assign(ns, std::vector<std::complex<double>>(nf));
  for (std::size_t s = 0; s < ns; ++s)
    for (std::size_t k = 0; k < nf; ++k) r.frf[s][k] = auto_f[k] > 0 ? cross[s][k] / auto_f[k] : 0.0;

  const double limit = o.valid_fraction * std::abs(r.force_spectrum[0]);
  r.valid_band = r.frequency.back();
  for (std::size_t k = 0; k < nf; ++k)
    if (std::abs(r.force_spectrum[k]) < limit) {
      r.valid_band = r.frequency[k];
      break;
    }
  return r;
}

}  // namespace raildyn
