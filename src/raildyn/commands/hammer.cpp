#include "raildyn/commands/hammer.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include "raildyn/analysis/octave.hpp"
#include "raildyn/analysis/peaks.hpp"
#include "raildyn/core/error.hpp"
#include "raildyn/core/parallel.hpp"
#include "raildyn/core/version.hpp"
#include "raildyn/io/receptance_writer.hpp"
#include "raildyn/io/result_writer.hpp"
#include "raildyn/solver/decay_rate.hpp"
#include "raildyn/solver/hammer_test.hpp"
#include "raildyn/solver/nonlinear_supports.hpp"

namespace raildyn {

namespace {

using Complex = std::complex<double>;
using json = nlohmann::ordered_json;

/// Prominence [dB] of the reported peaks and troughs of |H|.
constexpr double kProminence_dB = 1.0;

/// The force samples of hit h on the record (half-sine as in HammerOptions).
std::vector<double> hit_history(const HammerSpec& s, const HammerHit& h, std::size_t samples) {
  if (!h.history.empty()) return h.history;
  std::vector<double> f(samples, 0.0);
  for (std::size_t n = 0; n < samples; ++n) {
    const double t = static_cast<double>(n) * s.time_step;
    if (t > h.pulse_duration) break;
    f[n] = h.peak_force * std::sin(std::numbers::pi * t / h.pulse_duration);
  }
  return f;
}

HammerOptions options(const HammerSpec& s) {
  HammerOptions o;
  o.time_step = s.time_step;
  o.duration = s.duration;
  o.window_decay = s.window_decay;
  o.valid_fraction = std::pow(10.0, -s.valid_drop_dB / 20);
  return o;
}

void decay(const LoadedHammerCase& c, const Track& track, int threads, HammerResult& r) {
  const HammerSpec& s = c.hammer;
  const auto bands = analysis::third_octave_bands(s.decay_f_min, s.decay_f_max);
  std::vector<FrequencyBand> edges;
  for (const auto& b : bands) edges.push_back({b.lower, b.upper});
  HammerOptions o = options(s);
  // The pulse: the first hit at the decay point, else the first hit of the case.
  const HammerHit* hit = &s.hits.front();
  for (const HammerHit& h : s.hits)
    if (h.point == s.decay_point) {
      hit = &h;
      break;
    }
  o.force_histories = {hit_history(s, *hit, static_cast<std::size_t>(std::llround(s.duration / s.time_step)) + 1)};
  const double x = s.points[static_cast<std::size_t>(s.decay_point)].x;
  const DecayRate d = s.roving_sensors
                          ? roving_sensor_decay_rate(track, x, s.decay_distances, edges, s.decay_per_band, o)
                          : roving_decay_rate(track, x, s.decay_distances, edges, s.decay_per_band, o, threads);
  for (std::size_t b = 0; b < bands.size(); ++b) {
    r.decay_centre_Hz.push_back(bands[b].centre);
    r.decay_nominal.push_back(analysis::nominal_label(bands[b]));
    r.decay_rate.push_back(d.rate[b]);
  }
}

const char* unit_of(FrfQuantity q) { return frf_quantity_unit(q); }

void write_frf_csv(const OutputFolder& folder, const HammerSpec& s, const HammerResult& r, FrfQuantity q) {
  std::string text = "f_Hz";
  for (const HammerGroup& g : r.groups)
    for (int sensor : s.sensors)
      text += fmt::format(",{0}_abs_{1},{0}_phase_rad,{0}_re_{1},{0}_im_{1}", hammer_frf_name(s, g.point, sensor),
                          unit_of(q));
  text += '\n';
  for (std::size_t k = 0; k < r.f.size(); ++k) {
    fmt::format_to(std::back_inserter(text), "{:.17g}", r.f[k]);
    for (const HammerGroup& g : r.groups)
      for (std::size_t j = 0; j < s.sensors.size(); ++j) {
        const Complex h = hammer_quantity(q, g.receptance[j][r.bin[k]], r.f[k]);
        fmt::format_to(std::back_inserter(text), ",{:.17g},{:.17g},{:.17g},{:.17g}", std::abs(h), std::arg(h), h.real(),
                       h.imag());
      }
    text += '\n';
  }
  write_text_file(folder.file(fmt::format("{}.csv", frf_quantity_name(q))), text);
}

void write_hits_csv(const OutputFolder& folder, const HammerSpec& s, const HammerResult& r) {
  std::string text = "t_s";
  for (const HammerGroup& g : r.groups) {
    text += fmt::format(",{}_force_N", s.points[static_cast<std::size_t>(g.point)].name);
    for (int sensor : s.sensors) text += fmt::format(",{}_acc_m_per_s2", hammer_frf_name(s, g.point, sensor));
  }
  text += '\n';
  for (std::size_t n = 0; n < r.samples; ++n) {
    fmt::format_to(std::back_inserter(text), "{:.17g}", static_cast<double>(n) * r.time_step);
    for (const HammerGroup& g : r.groups) {
      fmt::format_to(std::back_inserter(text), ",{:.17g}", g.force[n]);
      for (const auto& a : g.acceleration) fmt::format_to(std::back_inserter(text), ",{:.17g}", a[n]);
    }
    text += '\n';
  }
  write_text_file(folder.file("hits.csv"), text);
}

}  // namespace

json hammer_summary(const LoadedHammerCase& c, const std::string& case_file, const HammerResult& r) {
  const HammerSpec& s = c.hammer;
  json o;
  o["raildyn_version"] = kVersion;
  o["command"] = "hammer";
  o["case_file"] = case_file;
  o["title"] = c.base.title;
  json pts = json::array();
  for (const HammerPoint& p : s.points) {
    json q;
    q["name"] = p.name;
    q["x_m"] = p.x;
    if (!p.at.empty()) q["at"] = p.at;
    pts.push_back(q);
  }
  o["points"] = pts;
  json groups = json::array();
  for (const HammerGroup& g : r.groups) {
    json q;
    q["point"] = s.points[static_cast<std::size_t>(g.point)].name;
    q["hits"] = g.hits.size();
    q["valid_band_Hz"] = {0.0, g.valid_band_Hz};
    q["valid_drop_dB"] = s.valid_drop_dB;
    q["force_spectrum_peak_N_s"] = g.force_peak;
    json frfs = json::array();
    for (std::size_t j = 0; j < s.sensors.size(); ++j) {
      json fr;
      fr["name"] = hammer_frf_name(s, g.point, s.sensors[j]);
      fr["sensor"] = s.points[static_cast<std::size_t>(s.sensors[j])].name;
      json peaks = json::object(), troughs = json::object();
      for (FrfQuantity qu : s.quantities) {
        std::vector<double> f, db;
        for (std::size_t k = 0; k < r.f.size() && r.f[k] < g.valid_band_Hz; ++k) {
          f.push_back(r.f[k]);
          db.push_back(analysis::decibel(std::abs(hammer_quantity(qu, g.receptance[j][r.bin[k]], r.f[k]))));
        }
        const std::string key = fmt::format("abs_{}", unit_of(qu));
        for (int sign : {+1, -1}) {
          json list = json::array();
          if (f.size() >= 3)
            for (const auto& e : analysis::spectrum_extremes(f, db, false, kProminence_dB, sign))
              list.push_back({{"f_Hz", e.f}, {key, e.magnitude}, {"prominence_dB", e.prominence_dB}});
          (sign > 0 ? peaks : troughs)[frf_quantity_name(qu)] = list;
        }
      }
      fr["peaks"] = peaks;
      fr["troughs"] = troughs;
      frfs.push_back(fr);
    }
    q["frfs"] = frfs;
    groups.push_back(q);
  }
  o["hit_points"] = groups;
  if (s.roving) {
    json d;
    d["method"] = s.roving_sensors ? "roving sensors (hammer fixed)" : "roving hammer (sensor fixed)";
    d["at"] = s.points[static_cast<std::size_t>(s.decay_point)].name;
    d["distances_m"] = s.decay_distances;
    json rows = json::array();
    for (std::size_t b = 0; b < r.decay_rate.size(); ++b)
      rows.push_back({{"f_nominal_Hz", r.decay_nominal[b]},
                      {"f_centre_Hz", r.decay_centre_Hz[b]},
                      {"decay_rate_dB_per_m", r.decay_rate[b]}});
    d["bands"] = rows;
    o["decay_rate"] = d;
  }
  o["time_step_s"] = r.time_step;
  o["samples"] = r.samples;
  o["fft_length"] = r.fft_length;
  o["frequency_resolution_Hz"] = 1 / (static_cast<double>(r.fft_length) * r.time_step);
  o["dofs"] = r.dofs;
  o["wall_s"] = r.wall_s;
  o["files"] = r.files;
  o["notes"] = c.notes;
  o["input"] = c.effective;
  return o;
}

Complex hammer_quantity(FrfQuantity q, Complex a, double f) {
  const double w = 2 * std::numbers::pi * f;
  switch (q) {
    case FrfQuantity::mobility: return Complex(0, w) * a;
    case FrfQuantity::accelerance: return -(w * w) * a;
    default: return a;
  }
}

HammerResult compute_hammer(const LoadedHammerCase& c, int threads) {
  if (threads < 1) throw InputError(fmt::format("--threads {}: must be >= 1", threads));
  const auto start = std::chrono::steady_clock::now();
  const HammerSpec& s = c.hammer;
  const Track track(linearised_track_spec(c.base.track));  // as `raildyn receptance` (theory §1.9)
  HammerResult r;
  r.time_step = s.time_step;
  r.samples = static_cast<std::size_t>(std::llround(s.duration / s.time_step)) + 1;
  r.dofs = track.dofs();
  std::vector<double> sensors;
  for (int j : s.sensors) sensors.push_back(s.points[static_cast<std::size_t>(j)].x);
  const double drop = std::pow(10.0, -s.valid_drop_dB / 10);  // on P = |F|²
  std::vector<HammerGroup> groups;
  for (std::size_t p = 0; p < s.points.size(); ++p) {
    HammerGroup g;
    g.point = static_cast<int>(p);
    for (std::size_t h = 0; h < s.hits.size(); ++h)
      if (s.hits[h].point == g.point) g.hits.push_back(static_cast<int>(h));
    if (!g.hits.empty()) groups.push_back(std::move(g));
  }
  // Every hit of every point in one Newmark loop, one column per hit (the
  // columns split into `threads` blocks; the results do not depend on it).
  std::vector<HammerPointHits> points;
  for (const HammerGroup& g : groups) {
    HammerPointHits p{s.points[static_cast<std::size_t>(g.point)].x, {}};
    for (int h : g.hits) p.force_histories.push_back(hit_history(s, s.hits[static_cast<std::size_t>(h)], r.samples));
    points.push_back(std::move(p));
  }
  std::vector<HammerTestResult> tests = simulated_hammer_tests(track, points, sensors, options(s), threads);
  std::vector<std::vector<double>> frequency(groups.size());
  std::vector<std::size_t> fft_length(groups.size());
  for (std::size_t i = 0; i < groups.size(); ++i) {
    HammerGroup& g = groups[i];
    HammerTestResult& t = tests[i];
    std::size_t peak = 0;
    for (std::size_t k = 0; k < t.force_power.size(); ++k)
      if (t.force_power[k] > t.force_power[peak]) peak = k;
    g.force_peak = std::sqrt(t.force_power[peak]);
    g.valid_band_Hz = t.frequency.back();
    for (std::size_t k = peak; k < t.force_power.size(); ++k)
      if (t.force_power[k] < drop * t.force_power[peak]) {
        g.valid_band_Hz = t.frequency[k];
        break;
      }
    g.receptance = std::move(t.frf);
    g.force = std::move(t.force);
    g.acceleration = std::move(t.acceleration);
    frequency[i] = std::move(t.frequency);
    fft_length[i] = t.fft_length;
  }
  r.groups = std::move(groups);
  r.fft_length = fft_length.front();  // the same record length for every hit
  for (std::size_t k = 1; k < frequency.front().size() && frequency.front()[k] <= s.f_max; ++k) {
    r.f.push_back(frequency.front()[k]);
    r.bin.push_back(k);
  }
  if (s.roving) decay(c, track, threads, r);
  for (FrfQuantity q : s.quantities) r.files.push_back(fmt::format("{}.csv", frf_quantity_name(q)));
  r.files.push_back("hits.csv");
  if (s.roving) r.files.push_back("decay_rate.csv");
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

HammerResult hammer_command(const LoadedHammerCase& c, const std::string& case_file, const std::string& out,
                            bool overwrite, int threads) {
  if (threads < 1) throw InputError(fmt::format("--threads {}: must be >= 1", threads));
  OutputFolder folder(out, overwrite);  // fails early if OUT exists
  const HammerResult r = compute_hammer(c, threads);
  const HammerSpec& s = c.hammer;
  for (FrfQuantity q : s.quantities) write_frf_csv(folder, s, r, q);
  write_hits_csv(folder, s, r);
  if (s.roving) {
    std::string text = "f_centre_Hz,f_nominal_Hz,decay_rate_dB_per_m\n";
    for (std::size_t b = 0; b < r.decay_rate.size(); ++b)
      fmt::format_to(std::back_inserter(text), "{:.17g},{},{:.17g}\n", r.decay_centre_Hz[b], r.decay_nominal[b],
                     r.decay_rate[b]);
    write_text_file(folder.file("decay_rate.csv"), text);
  }
  write_json(folder.file("summary.json"), hammer_summary(c, case_file, r));
  folder.commit();
  return r;
}

}  // namespace raildyn
