#pragma once
/// @file
/// `raildyn study STUDY.toml -o OUT`: parameter studies on a time-domain case
/// (docs/input.md §10).
///
/// A study file has one table [study]: a base case (`base`, a `raildyn run`
/// case file, path relative to the study file), fixed overrides applied to
/// every case ([study.set]) and variations: [[study.scale]] multiplies the
/// base value of a key by each of its `factors`, [[study.sweep]] sets a key to
/// each of its `values` (SI numbers or strings with units, as in a case
/// file). mode = "one_at_a_time" (default) gives case 0 = the base case, then
/// each level of each variation alone; mode = "grid" gives the cartesian
/// product of all levels. Overrides go through the same reader as `--set`
/// (case_reader.hpp), so every case is checked exactly like a case file.
///
/// load_study() reads the study file and loads (validates) every case, so
/// that an input error in any case stops the study before anything runs; its
/// messages name the study file and line, the case and the key:
///     study.toml:12: case 3 (track.pad.stiffness x3): track.pad.stiffness = …: must be …
/// study_command() runs the cases in parallel (simulation/study.hpp) and
/// writes OUT (under a temporary name, renamed when complete):
///   - study.csv: one row per case: case, status, label, per variation
///     (`<key>_factor` for a scale) and `<key>_<SI unit>` with the case's
///     effective value in SI, then per wheel the summary scalars
///     (`<w>_static_contact_force_N`, … as in summary.json), the
///     post-processing indicators (`<w>_ind_<name>`) and low-pass maxima if
///     the case has them, steps and dofs;
///   - study.json: the study as read, and per case the same values with the
///     effective variation and the overrides applied;
///   - cases/<NNN>/: summary.json (+ psd.csv) and timeseries.csv (unless
///     write_timeseries = false) exactly as `raildyn run` writes them, with a
///     `study` section added to summary.json; a failed case has failed.json.
/// study.csv and study.json hold no wall times: they are byte-identical for
/// any thread count.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "raildyn/io/case_reader.hpp"
#include "raildyn/simulation/study.hpp"

namespace raildyn {

/// One varied input key of a study, with its levels.
struct StudyVariation {
  enum class Kind { scale, sweep };
  Kind kind = Kind::scale;
  std::string key;                  ///< dotted path as for `--set`, e.g. "track.pad.stiffness"
  long line = 0;                    ///< line of `key` in the study file
  std::string unit;                 ///< SI unit of the value ("N/m"); "" dimensionless or not a number;
                                    ///< "SI" if only plain numbers were given (unit not known)
  std::vector<std::string> labels;  ///< per level, as written: "3", "1/3" (scale), "100 km/h" (sweep)
  std::vector<std::string> values;  ///< per level, the override value as TOML text
  std::vector<double> factors;      ///< scale: per level
  std::vector<long> lines;          ///< per level, its line in the study file
  double base_value = 0;            ///< scale: the base case's value in SI
};

/// One case of a study.
struct StudyCase {
  std::string label;                   ///< "base", "track.pad.stiffness x3", "vehicle.speed = 50 km/h; …"
  std::vector<int> levels;             ///< per variation: the level, or -1 for the base value
  std::vector<std::string> overrides;  ///< "key=value", in the order applied ([study.set], --set, variations)
  LoadedCase loaded;                   ///< the validated case
};

/// A study as read: every case loaded and validated.
struct Study {
  std::string file;          ///< the study file as given
  std::string title;
  std::string base_file;     ///< the base case file (resolved against the study file's folder)
  std::string mode;          ///< "one_at_a_time" or "grid"
  bool write_timeseries = true;
  std::vector<std::string> set;  ///< the fixed overrides "key=value" ([study.set], then --set)
  std::vector<StudyVariation> variations;  ///< in the order of the study file
  std::vector<StudyCase> cases;
};

/// Reads the study file `path` and validates every case; `extra_sets`
/// ("key=value", e.g. from `--set`) are applied to every case after
/// [study.set]. @throws InputError (file:line messages, see above).
Study load_study(const std::string& path, const std::vector<std::string>& extra_sets = {});

/// Same, from TOML text; `name` is the file name for messages, and relative
/// `base` paths are resolved against its folder.
Study load_study_text(const std::string& text, const std::string& name,
                      const std::vector<std::string>& extra_sets = {});

/// Runs every case of `study` on `threads` worker threads and writes the
/// folder `out` (see above). `progress(done, total)` (optional) is called
/// after each case, from the worker threads. Returns the study.json document
/// with the results of every case.
/// @throws InputError (`out` exists without `overwrite`, threads < 1),
/// std::runtime_error (writing); a failing case does not throw.
nlohmann::ordered_json study_command(const Study& study, const std::string& out, bool overwrite, int threads,
                                     const std::function<void(std::size_t, std::size_t)>& progress = {});

// Building blocks of study_command(), shared with the MPI driver (study_mpi.hpp).

/// Runs the cases `indices` of `study` on `threads` worker threads, writing
/// each case's folder `cases_dir`/NNN as study_command() does, and returns
/// per case (in the order of `indices`) what study.json keeps of it: `status`,
/// `message` (failed), or `steps`, `dofs`, `wheels`, `postprocess` (ok).
/// `progress(done, indices.size())` (optional) is called after each case.
/// The keys of `study_info` (an object, or null) are added to the `study`
/// section of each case's summary.json / failed.json (e.g. the MPI rank).
std::vector<nlohmann::ordered_json> run_study_cases(const Study& study, const std::filesystem::path& cases_dir,
                                                    const std::vector<std::size_t>& indices, int threads,
                                                    const std::function<void(std::size_t, std::size_t)>& progress = {},
                                                    const nlohmann::ordered_json& study_info = nullptr);

/// The study.json document from the outcomes of every case, in case order
/// (outcomes.size() == study.cases.size()).
nlohmann::ordered_json study_document(const Study& study, const std::vector<nlohmann::ordered_json>& outcomes);

/// Writes study.csv and study.json of `doc` (from study_document()) into the folder `dir`.
void write_study_tables(const std::filesystem::path& dir, const nlohmann::ordered_json& doc);

}  // namespace raildyn
