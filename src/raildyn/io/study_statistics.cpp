#include "raildyn/io/study_statistics.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "raildyn/analysis/sample_statistics.hpp"
#include "raildyn/core/error.hpp"

namespace raildyn {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

/// The statistics of P_max and P_min, one object each, in this order.
constexpr const char* kQuantities[] = {"max_contact_force_N", "min_contact_force_N"};
constexpr const char* kStatistics[] = {"mean", "std", "ci95_low", "ci95_high", "p5", "p50", "p95", "min", "max"};

json number(double v) { return std::isfinite(v) ? json(v) : json(); }

json summary_json(const analysis::SampleSummary& s) {
  return {{"samples", s.n},
          {"mean", number(s.mean)},
          {"std", number(s.std)},
          {"ci95_low", number(s.ci_low)},
          {"ci95_high", number(s.ci_high)},
          {"p5", number(s.p5)},
          {"p50", number(s.p50)},
          {"p95", number(s.p95)},
          {"min", number(s.min)},
          {"max", number(s.max)}};
}

/// The case indices of each point, in case order.
std::vector<std::vector<std::size_t>> cases_of_points(const StudySpec& study) {
  std::vector<std::vector<std::size_t>> out(study.points.size());
  for (std::size_t i = 0; i < study.cases.size(); ++i)
    out.at(static_cast<std::size_t>(study.cases[i].point)).push_back(i);
  return out;
}

/// The PSD statistics of one point: per wheel with a PSD, per frequency.
struct PointPsd {
  std::size_t samples = 0;
  const std::vector<double>* frequency = nullptr;
  std::vector<std::string> wheels;
  std::vector<std::vector<analysis::SampleSummary>> stats;  // [wheel][frequency]
};

PointPsd point_psd(const StudyResult& result, const std::vector<std::size_t>& cases) {
  PointPsd p;
  std::vector<const CasePsd*> with;
  for (std::size_t i : cases) {
    const StudyCaseResult& c = result.cases[i];
    if (c.status != CaseStatus::ok || !c.psd) continue;
    if (!with.empty() && (c.psd->frequency != with.front()->frequency || c.psd->wheels != with.front()->wheels))
      throw std::runtime_error(fmt::format(
          "case {}: its psd.csv has other frequencies or wheels than the first sample of its point; the samples of "
          "a point differ only in their seeds",
          i));
    with.push_back(&*c.psd);
  }
  if (with.empty()) return p;
  p.samples = with.size();
  p.frequency = &with.front()->frequency;
  p.wheels = with.front()->wheels;
  std::vector<double> x(with.size());
  for (std::size_t w = 0; w < p.wheels.size(); ++w) {
    p.stats.emplace_back();
    for (std::size_t f = 0; f < p.frequency->size(); ++f) {
      for (std::size_t k = 0; k < with.size(); ++k) x[k] = with[k]->values[w][f];
      p.stats.back().push_back(analysis::summarize_samples(x));
    }
  }
  return p;
}

/// One number of a psd.csv.
double parse_number(const std::string& s, const fs::path& file, std::size_t line) {
  double v = 0;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, v);
  if (ec != std::errc() || ptr != end || s.empty())
    throw InputError(
        fmt::format("{}:{}: '{}' is not a number; not a psd.csv written by raildyn", file.string(), line, s));
  return v;
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string f; std::getline(in, f, ',');) out.push_back(f);
  return out;
}

CasePsd read_psd_csv(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open it", file.string()));
  CasePsd p;
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> head = split_csv_line(line);
  constexpr std::string_view prefix = "psd_F_", suffix = "_N2_per_Hz";
  if (head.size() < 2 || head[0] != "f_Hz")
    throw InputError(fmt::format("{}:1: expected the columns f_Hz, psd_F_<wheel>_N2_per_Hz, …", file.string()));
  for (std::size_t k = 1; k < head.size(); ++k) {
    const std::string& h = head[k];
    if (h.size() <= prefix.size() + suffix.size() || h.compare(0, prefix.size(), prefix) != 0 ||
        h.compare(h.size() - suffix.size(), suffix.size(), suffix) != 0)
      throw InputError(fmt::format("{}:1: column '{}': expected psd_F_<wheel>_N2_per_Hz", file.string(), h));
    p.wheels.push_back(h.substr(prefix.size(), h.size() - prefix.size() - suffix.size()));
  }
  p.values.resize(p.wheels.size());
  for (std::size_t n = 2; std::getline(in, line); ++n) {
    const std::vector<std::string> f = split_csv_line(line);
    if (f.size() != head.size())
      throw InputError(fmt::format("{}:{}: {} fields, expected {}", file.string(), n, f.size(), head.size()));
    p.frequency.push_back(parse_number(f[0], file, n));
    for (std::size_t k = 1; k < f.size(); ++k) p.values[k - 1].push_back(parse_number(f[k], file, n));
  }
  return p;
}

}  // namespace

void read_case_psds(const fs::path& cases_dir, const StudySpec& study, StudyResult& result) {
  if (study.samples.count == 0) return;
  const std::size_t n = study.cases.size();
  for (std::size_t i = 0; i < result.cases.size() && i < n; ++i) {
    StudyCaseResult& c = result.cases[i];
    c.psd.reset();
    if (c.status != CaseStatus::ok) continue;
    const fs::path file = cases_dir / case_folder(i, n) / "psd.csv";
    std::error_code ec;
    if (fs::is_regular_file(file, ec)) c.psd = read_psd_csv(file);
  }
}

json monte_carlo_json(const StudySpec& study, const StudyResult& result) {
  if (study.samples.count == 0) throw std::logic_error("monte_carlo_json: the study has no samples");
  json mc;
  mc["definitions"] = {
      {"mean", "arithmetic mean over the samples that ran (status ok)"},
      {"std", "sample standard deviation, n - 1 in the denominator (null for one sample)"},
      {"ci95", "95 % confidence interval of the mean: mean -/+ t(0.975, n - 1) std / sqrt(n), Student t"},
      {"percentiles",
       "p5, p50, p95: linear interpolation between order statistics, h = (n - 1) q / 100 (Hyndman & Fan type 7, "
       "numpy's default)"}};
  const auto groups = cases_of_points(study);
  bool any_psd = false;
  mc["points"] = json::array();
  for (std::size_t p = 0; p < groups.size(); ++p) {
    const std::vector<std::size_t>& cases = groups[p];
    json j;
    j["point"] = p;
    j["label"] = study.points[p];
    j["cases"] = {cases.front(), cases.back()};
    std::vector<std::size_t> ok;
    for (std::size_t i : cases)
      if (result.cases[i].status == CaseStatus::ok) ok.push_back(i);
    j["samples"] = cases.size();
    j["ok"] = ok.size();
    j["wheels"] = json::object();
    if (!ok.empty()) {
      for (const auto& [wheel, _] : result.cases[ok.front()].wheels_json.items()) {
        json& w = j["wheels"][wheel];
        for (const char* q : kQuantities) {
          std::vector<double> x;
          for (std::size_t i : ok) {
            const json& c = result.cases[i].wheels_json;
            const json* v = c.contains(wheel) && c[wheel].contains(q) ? &c[wheel][q] : nullptr;
            if (!v || !v->is_number())
              throw std::runtime_error(fmt::format("case {}: no {} of wheel {} to summarise", i, q, wheel));
            x.push_back(v->get<double>());
          }
          w[q] = summary_json(analysis::summarize_samples(x));
        }
      }
    }
    const PointPsd psd = point_psd(result, cases);
    if (psd.samples > 0) {
      any_psd = true;
      const std::vector<double>& f = *psd.frequency;
      json s = {{"file", kMonteCarloPsdCsv},
                {"samples", psd.samples},
                {"frequencies", f.size()},
                {"resolution_Hz", number(f.size() >= 2 ? f[1] - f[0] : std::nan(""))},
                {"wheels", json::object()}};
      for (std::size_t w = 0; w < psd.wheels.size(); ++w) {
        std::size_t best = 0;  // the peak of the mean PSD above 0 Hz (the mean force is not removed at 0 Hz)
        for (std::size_t k = 1; k < f.size(); ++k)
          if (best == 0 || psd.stats[w][k].mean > psd.stats[w][best].mean) best = k;
        s["wheels"][psd.wheels[w]] = {{"peak_f_Hz", number(f.size() > 1 ? f[best] : std::nan(""))},
                                      {"peak_mean_N2_per_Hz", number(psd.stats[w][best].mean)}};
      }
      j["psd"] = s;
    }
    mc["points"].push_back(j);
  }
  mc["files"] = {{"statistics", kMonteCarloCsv}, {"psd", any_psd ? json(kMonteCarloPsdCsv) : json()}};
  return mc;
}

std::string monte_carlo_csv(const json& mc) {
  std::string out = "point,label,wheel,quantity";
  out += ",samples";
  for (const char* s : kStatistics) {
    out += ',';
    out += s;
  }
  out += '\n';
  const auto field = [](const json& v) {
    if (v.is_null()) return std::string();
    if (v.is_number_integer()) return fmt::format("{}", v.get<long long>());
    return fmt::format("{:.10g}", v.get<double>());
  };
  const auto quoted = [](const std::string& s) {
    if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + '"';
  };
  for (const json& p : mc["points"])
    for (const auto& [wheel, w] : p["wheels"].items())
      for (const char* q : kQuantities) {
        const json& s = w[q];
        out += fmt::format("{},{},{},{},{}", p["point"].get<std::size_t>(), quoted(p["label"].get<std::string>()),
                           quoted(wheel), q, field(s["samples"]));
        for (const char* k : kStatistics) {
          out += ',';
          out += field(s[k]);
        }
        out += '\n';
      }
  return out;
}

std::string monte_carlo_psd_csv(const StudySpec& study, const StudyResult& result) {
  std::string out;
  const auto groups = cases_of_points(study);
  const char* stats[] = {"mean", "std", "ci95_low", "ci95_high", "p5", "p50", "p95"};
  for (std::size_t p = 0; p < groups.size(); ++p) {
    const PointPsd psd = point_psd(result, groups[p]);
    if (psd.samples == 0) continue;
    if (out.empty()) {
      out = "point,wheel,f_Hz";
      for (const char* s : stats) out += fmt::format(",{}_N2_per_Hz", s);
      out += '\n';
    }
    for (std::size_t w = 0; w < psd.wheels.size(); ++w)
      for (std::size_t f = 0; f < psd.frequency->size(); ++f) {
        const analysis::SampleSummary& s = psd.stats[w][f];
        const auto g = [](double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : std::string(); };
        fmt::format_to(std::back_inserter(out), "{},{},{:.10g},{},{},{},{},{},{},{}\n", p, psd.wheels[w],
                       (*psd.frequency)[f], g(s.mean), g(s.std), g(s.ci_low), g(s.ci_high), g(s.p5), g(s.p50),
                       g(s.p95));
      }
  }
  return out;
}

}  // namespace raildyn
