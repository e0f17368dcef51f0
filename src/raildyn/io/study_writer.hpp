#pragma once
/// @file
/// The results of a parameter study (`raildyn study`, docs/input.md §10) as
/// typed structs, and the two tables written from them:
///   - study.csv: one row per case: case, status, label, per variation
///     (`<key>_factor` for a scale) and `<key>_<SI unit>` with the case's
///     effective value in SI, then per wheel the summary scalars
///     (`<w>_static_contact_force_N`, … as in summary.json), the
///     post-processing indicators (`<w>_ind_<name>`) and low-pass maxima
///     (`<w>_lowpass_<f>Hz_max_N`, `_min_N`) if the case has them, then steps,
///     dofs and warnings (their count); the columns are the union over the
///     rows, in order of first appearance (kStudyColumns below);
///   - study.json: the study as read, and per case the same values with the
///     effective variation and the overrides applied.
/// A Monte-Carlo study (`samples`, docs/input.md §10.6) adds to both the
/// sample and its seeds per case (study.csv columns `sample`,
/// `irregularity.K.seed`), to study.json its `samples` and the statistics
/// over the samples of each point (`monte_carlo`, io/study_statistics.hpp),
/// and writes monte_carlo.csv and monte_carlo_psd.csv.
/// Both hold no wall times: they are byte-identical for any thread count or
/// MPI rank count, and for a study resumed after an interruption.
/// Each case's own folder (cases/NNN/) is written by the command
/// (commands/study.hpp).

#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "raildyn/io/study_reader.hpp"
#include "raildyn/simulation/study.hpp"

namespace raildyn {

/// A case's psd.csv (io/result_writer.hpp) as read back: the Welch PSD of
/// each wheel's contact force at the values written (10 significant digits).
struct CasePsd {
  std::vector<double> frequency;            ///< [Hz]
  std::vector<std::string> wheels;          ///< the wheels with a PSD, in file order
  std::vector<std::vector<double>> values;  ///< per wheel, per frequency [N²/Hz]
};

/// What the study tables keep of one case.
struct StudyCaseResult {
  CaseStatus status = CaseStatus::ok;
  std::string message;                ///< status != ok: why
  long steps = 0;                     ///< ok: time steps done
  int dofs = 0;                       ///< ok: track + vehicle
  std::vector<WheelSummary> wheels;   ///< ok: per wheel, the leading wheel first
  std::vector<std::string> warnings;  ///< ok: doubts that did not stop the case, as in its summary.json
  /// ok: the "wheels" and "postprocess" sections of the case's summary.json
  /// (io/result_writer.hpp summary_json()), carried into the tables verbatim
  /// (null: no post-processing).
  nlohmann::ordered_json wheels_json, postprocess_json;
  /// ok, [postprocess] probe_lowpass: the "probes" section of its summary.json
  /// (null otherwise).
  nlohmann::ordered_json probes_json;
  /// ok, Monte-Carlo study, [postprocess] psd = true: its psd.csv (read_case_psds()).
  std::optional<CasePsd> psd;
};

/// The outcome of a study: one result per case, in case order.
struct StudyResult {
  std::vector<StudyCaseResult> cases;
  std::string output;  ///< the folder OUT
  int mpi_ranks = 0;   ///< ranks of an MPI study; 0: threads only
  /// Number of cases with status `s`.
  std::size_t count(CaseStatus s) const;
  /// Number of cases that failed (numerical or input error; not the interrupted ones).
  std::size_t failed() const { return count(CaseStatus::numerical_error) + count(CaseStatus::input_error); }
  bool interrupted() const { return count(CaseStatus::interrupted) > 0; }
};

/// The fixed columns of study.csv, spelled once: `leading` first in every
/// row, `trailing` last whatever the first row had. Between them: the
/// variation columns (`<key>_factor`, variation_column()) and the per-wheel
/// columns `<wheel>_<summary key>`, `<wheel>_ind_<indicator>`,
/// `<wheel>_lowpass_<f>Hz_max_N` / `_min_N`.
struct StudyColumns {
  static constexpr const char* leading[] = {"case", "status", "label"};
  static constexpr const char* trailing[] = {"steps", "dofs", "warnings"};
  static constexpr const char* factor_suffix = "_factor";
  static constexpr const char* indicator_infix = "_ind_";
};

/// Name of case `index`'s folder under cases/: zero-padded to 3 digits, more
/// if `count` needs them ("007", "1234").
std::string case_folder(std::size_t index, std::size_t count);

/// The study.json document of `study` and its `result`.
/// @throws std::logic_error if result.cases.size() != study.cases.size().
nlohmann::ordered_json study_document(const StudySpec& study, const StudyResult& result);

/// The text of study.csv for a study.json document (study_document()).
std::string study_csv(const nlohmann::ordered_json& doc);

/// Writes study.csv and study.json of `study` and `result` into the folder
/// `dir`; returns the study.json document. @throws std::runtime_error (writing).
nlohmann::ordered_json write_study_tables(const std::filesystem::path& dir, const StudySpec& study,
                                          const StudyResult& result);

/// Monte-Carlo study (study.samples.count > 0): fills StudyCaseResult::psd of
/// every ok case of `result` whose folder `cases_dir`/NNN has a psd.csv, from
/// that file, so that the mean PSD is the same whether the case ran now, on
/// another MPI rank or before an interruption. Does nothing otherwise.
/// @throws InputError if a psd.csv is not the table raildyn writes.
void read_case_psds(const std::filesystem::path& cases_dir, const StudySpec& study, StudyResult& result);

// --- Reading the tables back (`raildyn study --resume OUT`) ---------------

/// The study.json document in the folder `dir`.
/// @throws InputError if it is missing or not a study.json written by raildyn.
nlohmann::ordered_json read_study_json(const std::filesystem::path& dir);

/// The StudyResult that study.json `doc` was written from: study_document(study,
/// study_result_of(doc)) gives `doc` again, byte for byte, if `doc` was
/// written for `study` (the check of --resume). @throws InputError if `doc`
/// does not have the shape study_document() writes.
StudyResult study_result_of(const nlohmann::ordered_json& doc);

}  // namespace raildyn
