// Benchmarks of the kernels of a time step (never asserted: the machine is
// shared): the band solve and the band mass product on the flagship track
// (DIFF track A, 100 bays, 6 elements per bay) and on DIFF track model B, and
// the Hertz contact Newton solve for one and two wheels.
//
//   build/bench/bench_kernels [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include "yardstick.hpp"

#include "raildyn/io/case_reader.hpp"
#include "raildyn/simulation/case.hpp"
#include "raildyn/solver/banded.hpp"
#include "raildyn/solver/contact_solve.hpp"

namespace {

/// The Newmark matrices of an example's track (Δt of the example).
struct TrackMatrices {
  Eigen::SparseMatrix<double> khat, mass;
  int dofs = 0;
};

const TrackMatrices& matrices(int which) {
  static const auto make = [](const char* file) {
    const raildyn::CaseSpec spec = raildyn::load_case(std::string(RAILDYN_SOURCE_DIR "/examples/") + file).spec;
    const raildyn::CoupledModel model = raildyn::assemble(spec);
    const double dt = spec.time.time_step, b = spec.time.beta, g = spec.time.gamma;
    const raildyn::Track& t = model.track;
    TrackMatrices m;
    m.khat = t.stiffness() + g / (b * dt) * t.damping() + 1.0 / (b * dt * dt) * t.mass();
    m.mass = t.mass();
    m.dofs = t.dofs();
    return m;
  };
  static const TrackMatrices a = make("flagship_diff_dip.toml"), b = make("seed002_track_b_dip.toml");
  return which == 0 ? a : b;
}

void set_counters(benchmark::State& state, const TrackMatrices& m, int bandwidth) {
  state.counters["dofs"] = m.dofs;
  state.counters["bandwidth"] = bandwidth;
  state.counters["ns_per_dof"] = benchmark::Counter(
      static_cast<double>(m.dofs) * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

/// One forward and backward substitution with the band LDLᵀ factor of K̂.
void BandSolve(benchmark::State& state) {
  const TrackMatrices& m = matrices(static_cast<int>(state.range(0)));
  const raildyn::BandedCholesky chol(m.khat);
  Eigen::VectorXd x = Eigen::VectorXd::Ones(m.dofs);
  for (auto _ : state) {
    chol.solve_in_place(x);
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
  }
  set_counters(state, m, chol.bandwidth());
}
BENCHMARK(BandSolve)->ArgName("track_b")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

/// y = M x in band storage.
void BandMassProduct(benchmark::State& state) {
  const TrackMatrices& m = matrices(static_cast<int>(state.range(0)));
  const raildyn::SymmetricBand mass(m.mass);
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(m.dofs, 0.0, 1.0);
  Eigen::VectorXd y(m.dofs);
  for (auto _ : state) {
    mass.multiply(x, y);
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
  }
  set_counters(state, m, mass.bandwidth());
}
BENCHMARK(BandMassProduct)->ArgName("track_b")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

/// The contact Newton solve δ + A P(δ) = δ̂ of one step, 1 or 2 wheels, from
/// the previous step's compression (as in a time step).
void HertzNewton(benchmark::State& state) {
  const int nw = static_cast<int>(state.range(0));
  const double ch = 9.3e10;  // C_H of the seed-002 wheel on UIC60 [N/m^1.5]
  Eigen::MatrixXd A = Eigen::MatrixXd::Constant(nw, nw, 1e-10);
  A.diagonal().setConstant(3.0e-9);  // compliance of the rail and the wheel [m/N]
  // δ̂ for P ≈ 66 kN per wheel (δ ≈ 80 µm); the start is 5 µm off.
  const Eigen::VectorXd dhat = Eigen::VectorXd::Constant(nw, 2.8e-4);
  const Eigen::VectorXd hertz = Eigen::VectorXd::Constant(nw, ch);
  Eigen::VectorXd delta = Eigen::VectorXd::Constant(nw, 7.5e-5);
  for (auto _ : state) {
    Eigen::VectorXd d = delta;
    const raildyn::ContactSolveResult r = raildyn::solve_contact(A, dhat, hertz, d);
    benchmark::DoNotOptimize(r.iterations);
    benchmark::DoNotOptimize(d.data());
  }
  state.counters["wheels"] = nw;
}
BENCHMARK(HertzNewton)->Arg(1)->Arg(2)->Unit(benchmark::kNanosecond);

}  // namespace

RAILDYN_BENCHMARK_MAIN()
