#pragma once
/// @file
/// `raildyn study STUDY.toml -o OUT`: parameter studies on a time-domain case
/// (docs/input.md §10).
///
/// prepare_study() reads the study file into a StudySpec (io/study_reader.hpp:
/// every case loaded and validated, so that an input error in any case stops
/// the study before anything runs) and checks every case's resource estimate.
/// execute_study() runs the cases in parallel threads (simulation/study.hpp)
/// and writes OUT (under a temporary name, renamed when complete):
///   - study.csv and study.json from the StudyResult (io/study_writer.hpp);
///     a Monte-Carlo study (`samples`) also monte_carlo.csv and
///     monte_carlo_psd.csv, its statistics computed from the cases' psd.csv
///     as written (read_case_psds(), also for the kept cases of a resume);
///   - cases/<NNN>/: summary.json (+ psd.csv) and timeseries.csv (unless
///     write_timeseries = false) exactly as `raildyn run` writes them, with a
///     `study` section added to summary.json; a failed case has failed.json.
/// A failing case does not stop the others and does not throw: its status
/// and message are in its StudyCaseResult; an interrupted case (request_stop(),
/// core/interrupt.hpp) has interrupted.json instead of failed.json.
///
/// Resuming (`raildyn study --resume OUT`, request.resume): prepare_study()
/// reads the study named in OUT/study.json (or request.study_file) with the
/// overrides recorded there, execute_study() checks that OUT/study.json was
/// written for exactly this study (every case's label, overrides, effective
/// variation and the results kept: study.json rebuilt from them is byte-identical),
/// runs in place only the cases that are interrupted or whose folder has no
/// summary.json / failed.json, and rewrites study.csv and study.json: they are
/// byte-identical to those of an uninterrupted run. The MPI variant: study_mpi.hpp.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "raildyn/io/study_reader.hpp"
#include "raildyn/io/study_writer.hpp"

namespace raildyn {

struct StudyRequest {
  std::string study_file;         ///< the study file (TOML with a [study] table)
  std::vector<std::string> sets;  ///< overrides "key=value" of every case, after [study.set] (`--set`)
  std::string output;             ///< the folder OUT
  bool force = false;             ///< replace OUT if it exists (`--force`)
  bool allow_large = false;       ///< skip the resource estimates (`--allow-large`)
  int threads = 1;                ///< worker threads, one case each (results do not depend on it)
  /// Resume the study in the existing folder `output` (see above); study_file
  /// may be empty (then the one recorded in OUT/study.json); no `sets`, no `force`.
  bool resume = false;
  /// Optional: called after each case with (cases done, cases to run), from the worker threads.
  std::function<void(std::size_t, std::size_t)> progress;
};

/// Reads request.study_file with request.sets (resume: see above) and,
/// unless request.allow_large, checks each case's resources (simulation/resources.hpp).
/// @throws InputError (study file:line, case and key; a case beyond the
/// limits; resume: no OUT/study.json, --set given).
StudySpec prepare_study(const StudyRequest& request);

/// Runs every case of `study` on request.threads threads and writes
/// request.output (see above). @throws InputError (OUT exists without force,
/// threads < 1; resume: OUT was written by another study), std::runtime_error
/// (writing); a failing case does not throw.
StudyResult execute_study(const StudySpec& study, const StudyRequest& request);

// Building block of execute_study(), shared with the MPI driver (study_mpi.hpp).

/// Runs the cases `indices` of `study` on `threads` worker threads, writing
/// each case's folder `cases_dir`/NNN as execute_study() does, and returns
/// their results in the order of `indices`. `progress(done, indices.size())`
/// (optional) is called after each case. The keys of `study_info` (an
/// object, or null) are added to the `study` section of each case's
/// summary.json / failed.json (e.g. the MPI rank).
std::vector<StudyCaseResult> run_study_cases(const StudySpec& study, const std::filesystem::path& cases_dir,
                                             const std::vector<std::size_t>& indices, int threads,
                                             const std::function<void(std::size_t, std::size_t)>& progress = {},
                                             const nlohmann::ordered_json& study_info = nullptr);

}  // namespace raildyn
