#include "raildyn/solver/hammer_test.hpp"

#include <Eigen/SparseCholesky>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "raildyn/analysis/fft.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/core/parallel.hpp"
#include "raildyn/solver/banded.hpp"
#include "raildyn/solver/simd.hpp"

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

/// Newmark's constants, β = 1/4, γ = 1/2 (docs/theory.md §6).
struct Newmark {
  double dt, a0, a1, a2, a3, a4, a5;
  static constexpr double beta = 0.25, gamma = 0.5;
  explicit Newmark(double step)
      : dt(step),
        a0(1 / (beta * step * step)),
        a1(gamma / (beta * step)),
        a2(1 / (beta * step)),
        a3(1 / (2 * beta) - 1),
        a4(gamma / beta - 1),
        a5(step * (gamma / beta - 2) / 2) {}
};

/// The update of one step on `count` entries of the block, given u₁ = K̂⁻¹ rhs
/// in r: a₁ = a0 (u₁ − u) − a2 v − a3 a, v += Δt ((1 − γ) a + γ a₁), a = a₁
/// (u = u₁ by the caller's swap of r and u), and the next step's inputs to the M and C products,
/// p = a0 u + a2 v + a3 a and q = a1 u + a4 v + a5 a (each in the order of the
/// one-vector expressions).
[[gnu::always_inline]] inline void newmark_update_rows(const Newmark& k, std::size_t count, const double* __restrict r,
                                                       const double* __restrict u, double* __restrict v,
                                                       double* __restrict a, double* __restrict p,
                                                       double* __restrict q) {
  const double g1 = 1 - Newmark::gamma, g = Newmark::gamma;
  const double a0 = k.a0, a1 = k.a1, a2 = k.a2, a3 = k.a3, a4 = k.a4, a5 = k.a5, dt = k.dt;
  for (std::size_t i = 0; i < count; ++i) {
    const double u1 = r[i];
    const double an = a0 * (u1 - u[i]) - a2 * v[i] - a3 * a[i];
    const double vn = v[i] + dt * (g1 * a[i] + g * an);
    v[i] = vn;
    a[i] = an;
    p[i] = a0 * u1 + a2 * vn + a3 * an;
    q[i] = a1 * u1 + a4 * vn + a5 * an;
  }
}

void newmark_update_plain(const Newmark& k, std::size_t count, const double* r, const double* u, double* v, double* a,
                          double* p, double* q) {
  newmark_update_rows(k, count, r, u, v, a, p, q);
}

#if RAILDYN_HAVE_AVX2_KERNELS
RAILDYN_AVX2_KERNEL void newmark_update_avx2(const Newmark& k, std::size_t count, const double* r, const double* u,
                                             double* v, double* a, double* p, double* q) {
  newmark_update_rows(k, count, r, u, v, a, p, q);
}
#endif

void newmark_update(const Newmark& k, std::size_t count, const double* r, const double* u, double* v, double* a,
                    double* p, double* q) {
#if RAILDYN_HAVE_AVX2_KERNELS
  if (cpu_has_avx2()) return newmark_update_avx2(k, count, r, u, v, a, p, q);
#endif
  newmark_update_plain(k, count, r, u, v, a, p, q);
}

/// One simulated hit: its point and force samples; the records at the sensors.
struct HitColumn {
  std::size_t point = 0;
  const std::vector<double>* force = nullptr;
  bool keep_acceleration = false;  // the first hit of its point: its records are returned
  std::vector<std::vector<double>> disp, acc;
  std::vector<std::complex<double>> force_spectrum;
  std::vector<std::vector<std::complex<double>>> disp_spectrum;
};

}  // namespace

std::vector<HammerTestResult> simulated_hammer_tests(const Track& track, const std::vector<HammerPointHits>& points,
                                                     std::vector<double> x_sensors, const HammerOptions& o,
                                                     int threads) {
  const double dt = o.time_step;
  require(std::isfinite(dt) && dt > 0, "time_step " + std::to_string(dt) + " must be > 0 [s]");
  require(std::isfinite(o.duration) && o.duration >= dt,
          "duration " + std::to_string(o.duration) + " must be >= time_step [s]");
  require(std::isfinite(o.window_decay) && o.window_decay >= 0,
          "window_decay " + std::to_string(o.window_decay) + " must be >= 0 [s] (0 = no window)");
  require(std::isfinite(o.valid_fraction) && o.valid_fraction > 0 && o.valid_fraction < 1,
          "valid_fraction must be in (0, 1)");
  require(!x_sensors.empty(), "no sensor given");
  require(!points.empty(), "no hit point given");
  require(threads >= 1, "threads must be >= 1");
  const auto steps = static_cast<std::size_t>(std::llround(o.duration / dt));
  const std::size_t samples = steps + 1;

  // Force histories (one per hit) of every point.
  std::vector<std::vector<std::vector<double>>> hits(points.size());
  for (std::size_t p = 0; p < points.size(); ++p) {
    hits[p] = points[p].force_histories;
    if (hits[p].empty()) {
      require(std::isfinite(o.pulse_duration) && o.pulse_duration > 0, "pulse_duration must be > 0 [s]");
      require(std::isfinite(o.peak_force) && o.peak_force != 0, "peak_force must be finite and != 0 [N]");
      std::vector<double> f(samples, 0.0);
      for (std::size_t n = 0; n < samples; ++n) {
        const double t = static_cast<double>(n) * dt;
        if (t > o.pulse_duration) break;
        f[n] = o.peak_force * std::sin(std::numbers::pi * t / o.pulse_duration);
      }
      hits[p].push_back(std::move(f));
    }
    for (std::size_t h = 0; h < hits[p].size(); ++h) {
      require(!hits[p][h].empty() && hits[p][h].size() <= samples,
              "force history " + std::to_string(h) +
                  " must have 1 ... duration/time_step + 1 = " + std::to_string(samples) + " samples");
      for (double v : hits[p][h]) require(std::isfinite(v), "force history " + std::to_string(h) + " is not finite");
      hits[p][h].resize(samples, 0.0);
    }
  }

  std::vector<RailInterpolation> pf;
  for (const HammerPointHits& p : points) pf.push_back(track.rail_at(p.x));
  std::vector<RailInterpolation> ps;
  for (double x : x_sensors) ps.push_back(track.rail_at(x));
  const std::size_t ns = ps.size();
  std::vector<std::vector<double>> bubble(points.size(), std::vector<double>(ns));  // bubble[p][s]
  for (std::size_t p = 0; p < points.size(); ++p)
    for (std::size_t s = 0; s < ns; ++s) bubble[p][s] = track.bubble(ps[s], pf[p]);
  const int n = track.dofs();

  // One column per distinct hit; column_of[p][h].
  std::vector<HitColumn> columns;
  std::vector<std::vector<std::size_t>> column_of(points.size());
  for (std::size_t p = 0; p < points.size(); ++p)
    for (std::size_t h = 0; h < hits[p].size(); ++h) {
      std::size_t c = columns.size();
      for (std::size_t k = 0; k < h; ++k)
        if (hits[p][k] == hits[p][h]) c = column_of[p][k];
      if (c == columns.size()) {
        HitColumn col;
        col.point = p;
        col.force = &hits[p][h];
        col.keep_acceleration = h == 0;
        columns.push_back(std::move(col));
      }
      column_of[p].push_back(c);
    }

  const Newmark nm(dt);
  const auto& M = track.mass();
  const auto& C = track.damping();
  const Eigen::SparseMatrix<double> Kh = track.stiffness() + nm.a1 * C + nm.a0 * M;
  // DOFs are numbered along x: the matrices are banded.
  const BandedCholesky kh(Kh);
  if (!kh.info()) throw NumericalError("simulated_hammer_test: K^ could not be factorised");
  const SymmetricBand Mb(M), Cb(C);

  const std::size_t fft_length = analysis::fast_size(samples), nf = fft_length / 2 + 1;
  std::vector<double> window(samples, 1.0);
  if (o.window_decay > 0)
    for (std::size_t i = 0; i < samples; ++i) window[i] = std::exp(-static_cast<double>(i) * dt / o.window_decay);
  auto spectrum = [&](const std::vector<double>& x) {
    std::vector<double> in(fft_length, 0.0);
    for (std::size_t i = 0; i < samples; ++i) in[i] = x[i] * window[i] * dt;
    std::vector<std::complex<double>> out = analysis::rfft(in);  // FFTW, n/2 + 1 bins
    out.resize(nf);
    return out;
  };

  // Columns [begin, end) as one block: state by rows, X[i mp + c].
  auto march = [&](std::size_t begin, std::size_t end) {
    const int m = static_cast<int>(end - begin);
    // Rows of mp ≥ m entries, a multiple of 4 (the band kernels' fast path,
    // four columns at a time); the columns past m stay 0 (no load).
    const int mp = (m + 3) / 4 * 4;
    const std::size_t size = static_cast<std::size_t>(n) * static_cast<std::size_t>(mp);
    std::vector<double> U(size, 0.0), V(size, 0.0), A(size, 0.0), P(size, 0.0), Q(size, 0.0), R(size, 0.0);
    for (int c = 0; c < m; ++c) {
      HitColumn& col = columns[begin + static_cast<std::size_t>(c)];
      col.disp.assign(ns, std::vector<double>(samples));
      if (col.keep_acceleration) col.acc.assign(ns, std::vector<double>(samples));
      const double F0 = (*col.force)[0];
      if (F0 == 0) continue;
      Eigen::VectorXd load = Eigen::VectorXd::Zero(n);  // N(x_force)
      const RailInterpolation& q = pf[col.point];
      for (int k = 0; k < 4; ++k)
        if (q.dofs[k] >= 0) load[q.dofs[k]] += q.w[k];
      const Eigen::VectorXd a = initial_acceleration(M, load * F0);
      for (int i = 0; i < n; ++i) {
        const std::size_t e = static_cast<std::size_t>(i) * mp + c;
        A[e] = a[i];
        P[e] = nm.a3 * a[i];  // a0 u + a2 v + a3 a with u = v = 0
        Q[e] = nm.a5 * a[i];
      }
    }
    auto value = [&](const std::vector<double>& X, const RailInterpolation& q, int c) {
      double s = 0;
      for (int k = 0; k < 4; ++k)
        if (q.dofs[k] >= 0) s += q.w[k] * X[static_cast<std::size_t>(q.dofs[k]) * mp + c];
      return s;
    };
    auto record = [&](std::size_t i) {
      for (int c = 0; c < m; ++c) {
        HitColumn& col = columns[begin + static_cast<std::size_t>(c)];
        const double F = (*col.force)[i];
        for (std::size_t s = 0; s < ns; ++s) {
          col.disp[s][i] = value(U, ps[s], c) + bubble[col.point][s] * F;
          if (col.keep_acceleration) col.acc[s][i] = value(A, ps[s], c);
        }
      }
    };
    record(0);
    for (std::size_t i = 1; i < samples; ++i) {
      Mb.multiply_rows(P.data(), R.data(), mp, false);
      Cb.multiply_rows(Q.data(), R.data(), mp, true);
      for (int c = 0; c < m; ++c) {
        const HitColumn& col = columns[begin + static_cast<std::size_t>(c)];
        const double F = (*col.force)[i];
        const RailInterpolation& q = pf[col.point];
        for (int k = 0; k < 4; ++k)
          if (q.dofs[k] >= 0) R[static_cast<std::size_t>(q.dofs[k]) * mp + c] += q.w[k] * F;
      }
      kh.solve_rows_in_place(R.data(), mp);
      newmark_update(nm, size, R.data(), U.data(), V.data(), A.data(), P.data(), Q.data());
      U.swap(R);  // u = u₁; R is overwritten by the next step's product
      record(i);
    }
    for (double x : U)
      if (!std::isfinite(x)) throw NumericalError("simulated_hammer_test: the response is not finite");
    for (std::size_t c = begin; c < end; ++c) {
      HitColumn& col = columns[c];
      col.force_spectrum = spectrum(*col.force);
      col.disp_spectrum.clear();
      for (std::size_t s = 0; s < ns; ++s) col.disp_spectrum.push_back(spectrum(col.disp[s]));
    }
  };
  // Up to `threads` blocks of about equal width, marched side by side.
  const std::size_t blocks = std::min<std::size_t>(static_cast<std::size_t>(threads), columns.size());
  const std::size_t width = (columns.size() + blocks - 1) / blocks;
  parallel_chunks(columns.size(), width, threads, [&](std::size_t begin, std::size_t end) { march(begin, end); });

  std::vector<HammerTestResult> results(points.size());
  for (std::size_t p = 0; p < points.size(); ++p) {
    HammerTestResult& r = results[p];
    r.time_step = dt;
    r.fft_length = fft_length;
    r.frequency.resize(nf);
    for (std::size_t k = 0; k < nf; ++k)
      r.frequency[k] = static_cast<double>(k) / (static_cast<double>(r.fft_length) * dt);
    std::vector<std::vector<std::complex<double>>> cross(ns, std::vector<std::complex<double>>(nf, 0.0));
    std::vector<double> auto_f(nf, 0.0);
    for (std::size_t h = 0; h < hits[p].size(); ++h) {
      const HitColumn& col = columns[column_of[p][h]];
      const auto& Ff = col.force_spectrum;
      for (std::size_t k = 0; k < nf; ++k) auto_f[k] += std::norm(Ff[k]);
      for (std::size_t s = 0; s < ns; ++s) {
        const auto& Uf = col.disp_spectrum[s];
        for (std::size_t k = 0; k < nf; ++k) cross[s][k] += std::conj(Ff[k]) * Uf[k];
      }
    }
    HitColumn& first = columns[column_of[p][0]];
    r.force_spectrum = first.force_spectrum;
    r.force = hits[p][0];
    r.displacement = first.disp;
    r.acceleration = first.acc;
    r.force_power.resize(nf);
    for (std::size_t k = 0; k < nf; ++k) r.force_power[k] = auto_f[k] / static_cast<double>(hits[p].size());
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
  }
  return results;
}

HammerTestResult simulated_hammer_test(const Track& track, double x_force, std::vector<double> x_sensors,
                                       const HammerOptions& o) {
  std::vector<HammerTestResult> r =
      simulated_hammer_tests(track, {HammerPointHits{x_force, o.force_histories}}, std::move(x_sensors), o);
  return std::move(r.front());
}

}  // namespace raildyn
