#pragma once
/// @file
/// Statistics over the Monte-Carlo samples of a study (`raildyn study` with
/// `[study] samples = N`, docs/input.md §10.6; definitions docs/theory.md §13,
/// analysis/sample_statistics.hpp).
///
/// Per point (the N samples of one level combination, StudySpec::points) and
/// per wheel, over the samples that ran (status ok; failed and interrupted
/// ones are left out and counted):
///   - P_max and P_min (summary `max_contact_force_N`, `min_contact_force_N`):
///     n, mean, sample standard deviation, the 95 % confidence interval of
///     the mean (Student t), percentiles 5/50/95 (type 7), min, max;
///   - with `[postprocess] psd = true`: at each frequency of the cases'
///     psd.csv, the same statistics of the PSD of the contact force [N²/Hz];
///     in study.json only a summary (the frequencies, the resolution and the
///     peak of the mean PSD), the spectra in monte_carlo_psd.csv.
/// Everything is computed from what the tables keep of each case (study.json
/// values, psd.csv as written), in case order, so it is the same for any
/// thread or MPI rank count and after `--resume`.

#include <nlohmann/json.hpp>
#include <string>

#include "raildyn/io/study_reader.hpp"
#include "raildyn/io/study_writer.hpp"

namespace raildyn {

inline constexpr const char* kMonteCarloCsv = "monte_carlo.csv";
inline constexpr const char* kMonteCarloPsdCsv = "monte_carlo_psd.csv";

/// The `monte_carlo` section of study.json: definitions, and per point its
/// label, cases, counts, per wheel the statistics of P_max and P_min, and the
/// PSD summary. Statistics of a point without ok samples are absent
/// (`"wheels": {}`); std and the confidence interval are null for one sample.
/// @throws std::logic_error if `study` has no samples.
nlohmann::ordered_json monte_carlo_json(const StudySpec& study, const StudyResult& result);

/// monte_carlo.csv from the `monte_carlo` section: one row per point, wheel
/// and quantity: point, label, wheel, quantity, samples, mean, std,
/// ci95_low, ci95_high, p5, p50, p95, min, max (10 significant digits).
std::string monte_carlo_csv(const nlohmann::ordered_json& monte_carlo);

/// monte_carlo_psd.csv: one row per point, wheel and frequency: point, wheel,
/// f_Hz, then mean, std, ci95_low, ci95_high, p5, p50, p95 of the PSD, each
/// `<stat>_N2_per_Hz`; "" if no case has a PSD.
std::string monte_carlo_psd_csv(const StudySpec& study, const StudyResult& result);

}  // namespace raildyn
