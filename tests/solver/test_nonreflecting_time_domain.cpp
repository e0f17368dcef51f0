// The discrete-time non-reflecting boundary (docs/theory.md §7.4; `run`
// uses it through NewmarkSolver, tests/integration/test_nonreflecting_run.cpp):
// a short track integrated by
// Newmark's average acceleration with the semi-infinite track's boundary
// (M∞, C∞, K∞ on the end DOFs + the residual kernel h_k) against a long
// track, for a hammer-like hit at the centre sleeper.
#include <gtest/gtest.h>

#include <Eigen/SparseLU>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "../support/diff_track.hpp"
#include "raildyn/solver/nonreflecting_ends.hpp"

namespace raildyn {
namespace {

using testing::diff_track_a;
using SpMat = Eigen::SparseMatrix<double>;

struct Boundary {
  const std::vector<int>* dofs = nullptr;
  const NewmarkBoundary* b = nullptr;
  int terms = 0;  // kernel terms used
};

/// Rail displacement at x under a half-sine hit (1 kN, 0.5 ms) at x, Newmark
/// average acceleration from rest; `ends` add their boundary; `seconds` the
/// wall time of the steps.
std::vector<double> hammer(const Track& t, double x, double dt, int steps, const std::vector<Boundary>& ends,
                           double* seconds = nullptr) {
  const int n = t.dofs();
  std::vector<Eigen::Triplet<double>> tm, tc, tk;
  for (const Boundary& e : ends) {
    const auto& d = *e.dofs;
    for (std::size_t a = 0; a < d.size(); ++a)
      for (std::size_t b = 0; b < d.size(); ++b) {
        const auto ia = static_cast<Eigen::Index>(a), ib = static_cast<Eigen::Index>(b);
        tm.emplace_back(d[a], d[b], e.b->mass(ia, ib));
        tc.emplace_back(d[a], d[b], e.b->damping(ia, ib));
        tk.emplace_back(d[a], d[b], e.b->stiffness(ia, ib) + e.b->kernel[0](ia, ib));
      }
  }
  SpMat Mb(n, n), Cb(n, n), Kb(n, n);
  Mb.setFromTriplets(tm.begin(), tm.end());
  Cb.setFromTriplets(tc.begin(), tc.end());
  Kb.setFromTriplets(tk.begin(), tk.end());
  const SpMat M = t.mass() + Mb, C = t.damping() + Cb;
  const double a0 = 4 / (dt * dt), a1 = 2 / dt, a2 = 4 / dt;
  SpMat Kh = SpMat(t.stiffness() + Kb) + a1 * C + a0 * M;
  Kh.makeCompressed();
  Eigen::SparseLU<SpMat> lu(Kh);
  const RailInterpolation p = t.rail_at(x);
  Eigen::VectorXd load = Eigen::VectorXd::Zero(n), u = load, v = load, acc = load;
  for (int k = 0; k < 4; ++k)
    if (p.dofs[k] >= 0) load[p.dofs[k]] += p.w[k];
  std::vector<std::vector<Eigen::VectorXd>> hist(ends.size());  // end DOFs' u_n, newest last
  std::vector<double> out;
  const auto start = std::chrono::steady_clock::now();
  for (int step = 1; step <= steps; ++step) {
    const double time = step * dt, tp = 5e-4;
    const double force = time < tp ? 1e3 * std::sin(std::numbers::pi * time / tp) : 0.0;
    Eigen::VectorXd rhs = force * load + M * (a0 * u + a2 * v + acc) + C * (a1 * u + v);
    for (std::size_t e = 0; e < ends.size(); ++e) {  // history of the kernel: −Σ_{k≥1} h_k u_{n+1−k}
      const auto& d = *ends[e].dofs;
      const auto& h = hist[e];
      Eigen::VectorXd f = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(d.size()));
      const int K = std::min(ends[e].terms, static_cast<int>(h.size()) + 1);
      for (int k = 1; k < K; ++k) f -= ends[e].b->kernel[static_cast<std::size_t>(k)] * h[h.size() - k];
      for (std::size_t a = 0; a < d.size(); ++a) rhs[d[a]] += f[static_cast<Eigen::Index>(a)];
    }
    const Eigen::VectorXd un = lu.solve(rhs);
    const Eigen::VectorXd an = a0 * (un - u) - a2 * v - acc;
    v += 0.5 * dt * (acc + an);
    acc = an;
    u = un;
    for (std::size_t e = 0; e < ends.size(); ++e) {
      const auto& d = *ends[e].dofs;
      Eigen::VectorXd ue(static_cast<Eigen::Index>(d.size()));
      for (std::size_t a = 0; a < d.size(); ++a) ue[static_cast<Eigen::Index>(a)] = u[d[a]];
      hist[e].push_back(ue);
    }
    out.push_back(t.rail_value(u, p));
  }
  if (seconds) *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

double relative_error(const std::vector<double>& a, const std::vector<double>& ref) {
  double err = 0, peak = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    err = std::max(err, std::abs(a[i] - ref[i]));
    peak = std::max(peak, std::abs(ref[i]));
  }
  return err / peak;
}

// Track A, Δt = 20 µs, 30 ms after the hit: 8 bays with the discrete boundary
// against 400 clamped bays (whose end reflections come back after > 100 ms).
TEST(NonreflectingTimeDomain, ShortTrackWithTheDiscreteBoundaryFollowsALongTrack) {
  const double dt = 2e-5;
  const int steps = 1500;
  const TrackSpec long_spec = diff_track_a(400, 6);
  const std::vector<double> ref = hammer(Track(long_spec), long_spec.supports[200].position, dt, steps, {});

  TrackSpec clamped = diff_track_a(8, 6);
  const double x = clamped.supports[4].position;
  const double e_clamped = relative_error(hammer(Track(clamped), x, dt, steps, {}), ref);
  TrackSpec free_spec = clamped;
  free_spec.left_end = free_spec.right_end = RailEnd::free;
  const Track short_track(free_spec);
  const double e_free = relative_error(hammer(short_track, x, dt, steps, {}), ref);
  const NonreflectingEnds ends(short_track);
  const double far = 1e7;
  std::printf("8 bays: clamped %.3g, free %.3g (max |du| / max |u| of 400 bays)\n", e_clamped, e_free);
  std::vector<double> errors;
  for (int terms : {250, 1000, 1500}) {
    const NewmarkBoundary left = ends.newmark_boundary(0, dt, terms, 4 * terms, far);
    const NewmarkBoundary right = ends.newmark_boundary(1, dt, terms, 4 * terms, far);
    double seconds = 0;
    const std::vector<double> u =
        hammer(short_track, x, dt, steps, {{&ends.dofs(0), &left, terms}, {&ends.dofs(1), &right, terms}}, &seconds);
    const double e = relative_error(u, ref);
    errors.push_back(e);
    if (terms == 1500)
      for (int k : {0, 1, 10, 100, 300, 1000, 1499})
        std::printf("  |h_%d| = %.3g N/m (right end, Frobenius; K_inf %.3g)\n", k,
                    right.kernel[static_cast<std::size_t>(k)].norm(), right.stiffness.norm());
    std::printf("8 bays, discrete boundary, %d terms (%.0f ms of memory): %.3g; %.1f us per step\n", terms,
                terms * dt * 1e3, e, seconds / steps * 1e6);
  }
  // A kernel as long as the run (1500 steps) is exact: the short track is the
  // long one to round-off (measured 2.5e-11). Truncated kernels leave the
  // slowly decaying tail out (measured 0.6 % at 250 and 1000 terms).
  EXPECT_LT(errors.back(), 1e-8);
  EXPECT_LT(errors.front(), 0.1 * e_clamped);
}

}  // namespace
}  // namespace raildyn
