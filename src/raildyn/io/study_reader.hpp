#pragma once
/// @file
/// Reading a study file (`raildyn study STUDY.toml`, docs/input.md §10)
/// into a StudySpec: the cases, each loaded and validated.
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
/// Monte-Carlo samples (docs/input.md §10.6): `samples = N` runs every point
/// of the study (the cases above, or the base case alone) N times, sample
/// s = 0 … N−1 with the roughness seeds
///     seed(r, s) = seed_start + r·N + s
/// for the r-th varied roughness irregularity (r = 0 … R−1, in file order:
/// every `type = "roughness"` irregularity of the base case, or the one
/// `seed_irregularity = K`); with one roughness the seeds are seed_start …
/// seed_start + N − 1. The cases are point-major: case = point·N + s.
///
/// load_study() reads the study file and loads (validates) every case, so
/// that an input error in any case stops the study before anything runs; its
/// messages name the study file and line, the case and the key:
///     study.toml:12: case 3 (track.pad.stiffness x3): track.pad.stiffness = …: must be …
/// Running the cases: commands/study.hpp; the tables: io/study_writer.hpp.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "raildyn/io/case_reader.hpp"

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

/// `[study] samples`: Monte-Carlo samples over roughness seeds (docs/input.md §10.6).
struct StudySamples {
  int count = 0;                  ///< N samples per point; 0: not a Monte-Carlo study
  std::int64_t seed_start = 1;    ///< the first seed, 0 … 2⁶³ − 1
  std::vector<int> irregularity;  ///< indices K of the roughness irregularities whose seed varies, increasing
  long line = 0;                  ///< line of `samples` in the study file
  /// Seed of sample s of the r-th varied irregularity: seed_start + r·count + s.
  std::int64_t seed(std::size_t r, int s) const {
    return seed_start + static_cast<std::int64_t>(r) * count + static_cast<std::int64_t>(s);
  }
  /// The case key of the r-th varied seed, "irregularity.K.seed".
  std::string key(std::size_t r) const;
};

/// One case of a study.
struct StudyCase {
  std::string label;  ///< "base", "track.pad.stiffness x3", "vehicle.speed = 50 km/h; …", "… sample 3 (seed 4)"
  std::vector<int> levels;             ///< per variation: the level, or -1 for the base value
  int point = 0;                       ///< index of its point (its levels) in StudySpec::points
  int sample = -1;                     ///< Monte-Carlo: the sample s, 0 … N−1; -1 without samples
  std::vector<std::int64_t> seeds;     ///< Monte-Carlo: the seed of each varied irregularity (StudySamples::seed)
  std::vector<std::string> overrides;  ///< "key=value", in the order applied ([study.set], --set, variations)
  LoadedCase loaded;                   ///< the validated case
};

/// A study as read: every case loaded and validated.
struct StudySpec {
  std::string file;  ///< the study file as given
  std::string title;
  std::string base_file;  ///< the base case file (resolved against the study file's folder)
  std::string mode;       ///< "one_at_a_time" or "grid"
  bool write_timeseries = true;
  std::vector<std::string> set;            ///< the fixed overrides "key=value" ([study.set], then --set)
  std::vector<StudyVariation> variations;  ///< in the order of the study file
  StudySamples samples;                    ///< Monte-Carlo samples (count 0: none)
  /// Labels of the points (the distinct level combinations, in case order):
  /// without samples one per case (its label), with samples one per N cases.
  std::vector<std::string> points;
  std::vector<StudyCase> cases;
};

/// Reads the study file `path` and validates every case; `extra_sets`
/// ("key=value", e.g. from `--set`) are applied to every case after
/// [study.set]. @throws InputError (file:line messages, see above).
StudySpec load_study(const std::string& path, const std::vector<std::string>& extra_sets = {});

/// Same, from TOML text; `name` is the file name for messages, and relative
/// `base` paths are resolved against its folder.
StudySpec load_study_text(const std::string& text, const std::string& name,
                          const std::vector<std::string>& extra_sets = {});

/// Column name of a variation's value in study.csv: `<key>_<SI unit>`
/// ("track.pad.stiffness_N_per_m"), or the key if it has no unit.
std::string variation_column(const StudyVariation& v);

/// The value at the dotted path `key` ("track.pad.stiffness",
/// "irregularity.0.depth") of a JSON document such as LoadedCase::effective;
/// nullptr if there is none.
const nlohmann::ordered_json* json_at(const nlohmann::ordered_json& root, const std::string& key);

}  // namespace raildyn
