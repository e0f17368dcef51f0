#include "raildyn/commands/calibrate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "raildyn/analysis/peaks.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/solver/decay_rate.hpp"
#include "raildyn/solver/frequency_response.hpp"
#include "raildyn/solver/nonlinear_supports.hpp"
#include "raildyn/solver/periodic_track.hpp"

namespace raildyn {

namespace {

using Complex = std::complex<double>;

/// 20 / ln 10: dB per neper (a relative change δ of |H| is 8.686 δ dB).
constexpr double kDbPerNeper = 20 / std::numbers::ln10;

Complex convert(FrfQuantity q, Complex a, double w) {
  switch (q) {
    case FrfQuantity::mobility: return Complex(0, w) * a;
    case FrfQuantity::accelerance: return -(w * w) * a;
    default: return a;
  }
}

double wrap(double a) { return std::remainder(a, 2 * std::numbers::pi); }

bool direct(const CalibrateData& d) { return d.kind == CalibrateDataKind::frf && d.excitation == d.response; }

/// Which additional measurement would separate two correlated parameters.
std::string separation_hint(const CalibrateSpec& spec) {
  bool transfer = false, decay = false;
  for (const CalibrateData& d : spec.data) {
    transfer = transfer || (d.kind == CalibrateDataKind::frf && !direct(d));
    decay = decay || d.kind == CalibrateDataKind::decay_rate;
  }
  if (!transfer && !decay)
    return "the data hold only direct FRFs: add the decay rate (kind = \"decay_rate\"), which sees how the rail's "
           "waves attenuate along the track, or a transfer FRF (response at another point)";
  if (!decay) return "add the decay rate (kind = \"decay_rate\"), which weighs the support's damping along the track";
  if (!transfer) return "add a transfer FRF (response at another point than the excitation)";
  return "add an FRF at another position (above a sleeper and at mid-span) or widen the band around the resonances "
         "the two parameters shape";
}

/// Wald–Wolfowitz runs test of the signs of r: z = (R − μ)/σ (0 if all of one sign or too few).
double runs_z(const std::vector<double>& r) {
  double np = 0, nm = 0, runs = 0;
  int last = 0;
  for (double v : r) {
    const int s = v > 0 ? 1 : v < 0 ? -1 : 0;
    if (s == 0) continue;
    (s > 0 ? np : nm) += 1;
    if (s != last) runs += 1;
    last = s;
  }
  const double n = np + nm;
  if (np < 1 || nm < 1 || n < 10) return 0;
  const double mu = 2 * np * nm / n + 1;
  const double var = (mu - 1) * (mu - 2) / (n - 1);
  return var > 0 ? (runs - mu) / std::sqrt(var) : 0;
}

}  // namespace

std::vector<std::vector<Complex>> calibration_model(const LoadedCalibrateCase& c, const std::vector<double>& p) {
  const LoadedTrackCase tc = calibrated_track_case(c, p);
  const CalibrateSpec& spec = c.calibrate;
  const double x0 = tc.track.supports.front().position;  // the infinite track has its sleepers at x = j L
  std::optional<PeriodicTrack> infinite;
  std::optional<Track> finite;
  auto periodic = [&]() -> const PeriodicTrack& {
    if (!infinite) infinite.emplace(periodic_cell(tc.track));
    return *infinite;
  };
  std::vector<std::vector<Complex>> out(spec.data.size());
  std::vector<bool> done(spec.data.size(), false);
  for (std::size_t s = 0; s < spec.data.size(); ++s) {
    const CalibrateData& d = spec.data[s];
    if (done[s]) continue;
    std::vector<Complex>& h = out[s];
    h.resize(d.f.size());
    if (d.kind == CalibrateDataKind::decay_rate) {
      const PeriodicTrack& pt = periodic();
      const double L = pt.cell().spacing;
      std::vector<FrequencyBand> edges;
      for (const auto& b : d.bands) edges.push_back({b.lower, b.upper});
      const DecayRate dr = infinite_track_decay_rate(pt, 0.5 * L, en15461_distances(L), edges, 10);
      for (std::size_t k = 0; k < h.size(); ++k) h[k] = dr.rate[k];
      done[s] = true;
      continue;
    }
    // One solve for every FRF data set with this excitation point and these frequencies.
    std::vector<std::size_t> group;
    std::vector<double> xr;
    for (std::size_t t = s; t < spec.data.size(); ++t) {
      const CalibrateData& e = spec.data[t];
      if (done[t] || e.kind != CalibrateDataKind::frf || e.excitation != d.excitation || e.f != d.f) continue;
      group.push_back(t);
      xr.push_back(tc.receptance.points[static_cast<std::size_t>(e.response)].x);
      done[t] = true;
    }
    const double xe = tc.receptance.points[static_cast<std::size_t>(d.excitation)].x;
    Eigen::MatrixXcd alpha(static_cast<Eigen::Index>(d.f.size()), static_cast<Eigen::Index>(xr.size()));
    if (spec.infinite) {
      std::vector<double> rel;
      for (double x : xr) rel.push_back(x - x0);
      alpha = periodic().receptances(xe - x0, rel, d.f);
    } else {
      if (!finite) finite.emplace(linearised_track_spec(tc.track));
      const auto a = track_receptances(*finite, {xe}, xr, d.f);
      for (std::size_t k = 0; k < d.f.size(); ++k) alpha.row(static_cast<Eigen::Index>(k)) = a[k].row(0);
    }
    for (std::size_t g = 0; g < group.size(); ++g) {
      const CalibrateData& e = spec.data[group[g]];
      std::vector<Complex>& he = out[group[g]];
      he.resize(e.f.size());
      for (std::size_t k = 0; k < he.size(); ++k)
        he[k] = convert(e.quantity, alpha(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(g)),
                        2 * std::numbers::pi * e.f[k]);
    }
  }
  return out;
}

Eigen::VectorXd calibration_residuals(const LoadedCalibrateCase& c, const std::vector<double>& p) {
  const CalibrateSpec& spec = c.calibrate;
  const auto model = calibration_model(c, p);
  std::vector<double> r;
  for (std::size_t s = 0; s < spec.data.size(); ++s) {
    const CalibrateData& d = spec.data[s];
    for (std::size_t k = 0; k < d.f.size(); ++k) {
      const double w = d.weight[k];
      if (d.kind == CalibrateDataKind::decay_rate) {
        r.push_back(w * 20 * std::log10(model[s][k].real() / d.magnitude[k]));
        continue;
      }
      const Complex h = model[s][k];
      switch (spec.residual) {
        case CalibrateResidual::dB: r.push_back(w * 20 * std::log10(std::abs(h) / d.magnitude[k])); break;
        case CalibrateResidual::dB_phase:
          r.push_back(w * 20 * std::log10(std::abs(h) / d.magnitude[k]));
          r.push_back(w * kDbPerNeper * wrap(std::arg(h) - d.phase[k]));
          break;
        case CalibrateResidual::complex: {
          const Complex e = (h - std::polar(d.magnitude[k], d.phase[k])) / d.magnitude[k];
          r.push_back(w * kDbPerNeper * e.real());
          r.push_back(w * kDbPerNeper * e.imag());
          break;
        }
      }
    }
  }
  return Eigen::Map<const Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size()));
}

CalibrateResult compute_calibration(const LoadedCalibrateCase& c, int threads) {
  if (threads < 1) throw InputError(fmt::format("--threads {}: must be >= 1", threads));
  const auto start = std::chrono::steady_clock::now();
  const CalibrateSpec& spec = c.calibrate;
  std::vector<LogParameter> box;
  for (const CalibrateParameter& q : spec.parameters) box.push_back({q.start, q.lower, q.upper});
  LeastSquaresOptions options;
  options.starts = spec.starts;
  options.max_iterations = spec.max_iterations;
  options.threads = threads;
  const ResidualFunction f = [&c](const std::vector<double>& p) {
    try {
      return calibration_residuals(c, p);
    } catch (const InputError& e) {
      // Values inside the bounds that the case rejects (e.g. a ratio of two
      // parameters): the step is refused, as for a singular model.
      throw NumericalError(e.what());
    }
  };
  CalibrateResult r;
  r.fit = fit_log_parameters(f, box, options);
  const LeastSquaresFit& fit = r.fit;
  for (std::size_t i = 0; i < box.size(); ++i) {
    CalibratedParameter q;
    q.value = fit.values[i];
    q.log_sigma = fit.log_sigma[i];
    q.low = q.value * std::exp(-q.log_sigma);
    q.high = q.value * std::exp(q.log_sigma);
    q.at_bound = fit.at_bound[i];
    if (q.at_bound)
      r.warnings.push_back(
          fmt::format("{} = {:.6g} {} ended at a bound: the optimum may lie outside the bounds, and "
                      "its interval is not meaningful",
                      spec.parameters[i].key, q.value, spec.parameters[i].unit));
    r.parameters.push_back(q);
  }
  r.residual_count = fit.residuals.size();
  r.residual_rms =
      std::sqrt(fit.residuals.squaredNorm() / static_cast<double>(std::max<Eigen::Index>(1, fit.residuals.size())));

  // Per data set: fitted curve, residuals, bands, runs test.
  const auto model = calibration_model(c, fit.values);
  for (std::size_t s = 0; s < spec.data.size(); ++s) {
    const CalibrateData& d = spec.data[s];
    CalibratedData out;
    double sum = 0;
    for (std::size_t k = 0; k < d.f.size(); ++k) {
      const Complex h = model[s][k];
      const double level = d.kind == CalibrateDataKind::decay_rate ? h.real() : std::abs(h);
      out.fitted.push_back(level);
      if (d.kind == CalibrateDataKind::frf) out.fitted_phase.push_back(std::arg(h));
      out.residual_dB.push_back(20 * std::log10(level / d.magnitude[k]));
      sum += out.residual_dB.back() * out.residual_dB.back();
    }
    out.rms_dB = std::sqrt(sum / static_cast<double>(d.f.size()));
    for (const auto& b : analysis::third_octave_bands(d.f.front() / 1.13, d.f.back() * 1.13)) {
      BandResidual br;
      br.nominal_Hz = b.nominal;
      double s2 = 0;
      for (std::size_t k = 0; k < d.f.size(); ++k)
        if (d.f[k] >= b.lower && d.f[k] < b.upper) {
          ++br.count;
          s2 += out.residual_dB[k] * out.residual_dB[k];
        }
      if (br.count == 0) continue;
      br.rms_dB = std::sqrt(s2 / br.count);
      out.bands.push_back(br);
    }
    out.runs_z = runs_z(out.residual_dB);
    // Local misfit: a band whose residuals are far larger than the data set's
    // typical residual (robust scale: the median of r² is 0.455 σ² for noise):
    // Σ r²/σ² over the band's k points against the χ²_k quantile at z = 4 (Wilson–Hilferty).
    std::vector<double> r2;
    for (double v : out.residual_dB) r2.push_back(v * v);
    std::nth_element(r2.begin(), r2.begin() + static_cast<std::ptrdiff_t>(r2.size() / 2), r2.end());
    const double scale2 = r2[r2.size() / 2] / 0.4549;
    for (BandResidual& b : out.bands) {
      if (b.count < 2 || !(scale2 > 0)) continue;
      const double k = b.count, q = k * b.rms_dB * b.rms_dB / scale2;
      const double a = 2 / (9 * k), limit = k * std::pow(1 - a + kMisfitZ * std::sqrt(a), 3);
      b.misfit = q > limit;
    }
    std::string misfits;
    for (const BandResidual& b : out.bands)
      if (b.misfit) misfits += fmt::format("{}{:g} Hz", misfits.empty() ? "" : ", ", b.nominal_Hz);
    out.systematic = out.runs_z < kSystematicRunsZ || !misfits.empty();
    if (out.systematic)
      r.warnings.push_back(fmt::format(
          "data set '{}': the residuals are systematic, not noise ({}; rms {:.3g} dB): the model does not reproduce "
          "a feature of the measurement (see fit.csv), so the intervals understate the uncertainty",
          d.name,
          misfits.empty() ? fmt::format("runs test z = {:.2f} < {:g}", out.runs_z, kSystematicRunsZ)
                          : fmt::format("the one-third-octave bands at {} misfit", misfits),
          out.rms_dB));
    r.data.push_back(std::move(out));
  }

  const std::string hint = separation_hint(spec);
  for (Eigen::Index i = 0; i < fit.correlation.rows(); ++i)
    for (Eigen::Index j = i + 1; j < fit.correlation.cols(); ++j) {
      const double rho = fit.correlation(i, j);
      if (std::isnan(rho) || std::abs(rho) > spec.correlation_limit)
        r.correlated.push_back({static_cast<int>(i), static_cast<int>(j), rho, hint});
    }
  for (const CorrelatedPair& p : r.correlated)
    r.warnings.push_back(fmt::format("{} and {} are correlated (rho = {:.3f}): the data cannot separate them; {}",
                                     spec.parameters[static_cast<std::size_t>(p.i)].key,
                                     spec.parameters[static_cast<std::size_t>(p.j)].key, p.rho, p.hint));
  if (fit.rank_deficient)
    r.warnings.push_back(
        "the Jacobian is rank deficient: some combination of the parameters is not determined by "
        "the data (its sigma is inf)");
  r.set = parameter_overrides(spec, fit.values);
  std::string header = fmt::format("# raildyn calibrate: {} with the fitted values (without [calibrate]):\n", c.name);
  for (std::size_t i = 0; i < box.size(); ++i)
    header += fmt::format("#   {} = {:.6g} {} (1-sigma [{:.6g}, {:.6g}])\n", spec.parameters[i].key,
                          r.parameters[i].value, spec.parameters[i].unit, r.parameters[i].low, r.parameters[i].high);
  r.fitted_toml = fitted_case_text(c, fit.values, header + "\n");
  r.files = calibrate_files();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

CalibrateResult calibrate_command(const LoadedCalibrateCase& c, const std::string& case_file, const std::string& out,
                                  bool overwrite, int threads) {
  if (threads < 1) throw InputError(fmt::format("--threads {}: must be >= 1", threads));
  OutputFolder folder(out, overwrite);  // fails early if OUT exists
  const CalibrateResult r = compute_calibration(c, threads);
  write_calibration(folder, c, case_file, r);
  folder.commit();
  return r;
}

}  // namespace raildyn
