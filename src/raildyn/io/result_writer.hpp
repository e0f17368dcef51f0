#pragma once
/// @file
/// Writing results: the time-series CSV (streamed, buffered), summary.json,
/// and the output folder, which is written under a temporary name and
/// renamed into place only when complete, so that a failed run never leaves
/// a half-written result folder behind.

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "raildyn/simulation/case.hpp"

namespace raildyn {

/// Streams rows to a CSV file: header row of channel names, then one row per
/// record, numbers with 10 significant digits. Memory use is one buffer.
class CsvRecorder final : public Recorder {
 public:
  /// @throws EnvironmentError if the file cannot be created or written (disk full).
  explicit CsvRecorder(const std::filesystem::path& file);
  ~CsvRecorder() override;
  CsvRecorder(const CsvRecorder&) = delete;
  CsvRecorder& operator=(const CsvRecorder&) = delete;

  void begin(const std::vector<std::string>& channels) override;
  void record(const std::vector<double>& row) override;
  void end() override;
  long rows() const { return rows_; }

 private:
  void flush();
  std::string name_;
  std::FILE* f_ = nullptr;
  std::string buf_;
  long rows_ = 0;
};

/// Name of the marker file that raildyn writes into every result folder it
/// creates (and into each subfolder of one: study case folders, plot's
/// figures/). It lists the regular files raildyn wrote in that folder, one
/// name a line after `#` comment lines. `--force` replaces a folder only if
/// raildyn_output_folder_problem() finds nothing foreign in it.
inline constexpr const char* kOutputMarker = ".raildyn-output";

/// Writes kOutputMarker into `dir` and into each of its subfolders, each
/// listing the regular files of its own folder (sorted).
/// @throws EnvironmentError if a marker cannot be written.
void mark_output_folder(const std::filesystem::path& dir);

/// Why `dir` is not a folder that raildyn wrote and --force may replace, or
/// "" if it is: a folder with kOutputMarker holding only the files its marker
/// lists and subfolders that pass the same test (recursively). The reason is a
/// phrase completing "this folder …", e.g. "has no .raildyn-output marker" or
/// "holds thesis.tex, base.toml, which raildyn did not write". Never throws.
std::string raildyn_output_folder_problem(const std::filesystem::path& dir);

/// Refuses an output target that --force must never replace; `what` is how the
/// target was given (e.g. "-o out"). Refused, with an InputError naming the
/// target: a regular file or anything else that is not a folder, a symbolic
/// link, the working directory or one of its parents, and (unless
/// `delete_foreign`) a folder that raildyn_output_folder_problem() rejects.
/// Nothing is touched. Does nothing if `target` does not exist.
void check_replaceable(const std::filesystem::path& target, bool delete_foreign = false);

/// Refuses (InputError) an output target that is `input` itself or a folder
/// holding it (at any depth), e.g. `raildyn run out/case.toml -o out --force`.
/// `kind` names the input in the message ("case file").
void check_not_holding(const std::filesystem::path& target, const std::filesystem::path& input,
                       const std::string& kind);

/// An output folder written under a temporary sibling name and moved into
/// place by commit(); without commit() the temporary folder is removed.
/// commit() writes kOutputMarker into the folder and each of its subfolders.
class OutputFolder {
 public:
  /// Checks the target before anything is touched.
  /// @throws InputError if `target` is empty, exists and `overwrite` is false,
  ///   or exists and check_replaceable() refuses it (overwrite = --force).
  /// @throws EnvironmentError if the temporary folder cannot be created
  ///   (permission, read-only or full file system).
  OutputFolder(std::filesystem::path target, bool overwrite);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// Path of a file inside the (temporary) folder.
  std::filesystem::path file(const std::string& name) const { return tmp_ / name; }
  /// Replaces the target by the completed folder. The target is checked again
  /// (check_replaceable()): if something foreign appeared in it during the
  /// run, the new results stay in the temporary folder and InputError says where.
  /// @throws EnvironmentError if the folder cannot be renamed into place.
  void commit();

 private:
  std::filesystem::path target_, tmp_;
  bool overwrite_ = false, committed_ = false, keep_tmp_ = false;
};

/// `--force-delete-foreign`: moves an existing target that raildyn did not
/// write aside (to `<target>.foreign-<pid>`) so that a command can write the
/// target; finish() deletes it once the command has written the target, and
/// the destructor puts it back if the command did not.
class ForeignFolderAside {
 public:
  /// @throws InputError for a target that is never replaced (see
  ///   check_replaceable(): a file, a link, the working directory or a parent).
  /// @throws EnvironmentError if it cannot be moved aside.
  explicit ForeignFolderAside(std::filesystem::path target);
  ~ForeignFolderAside();
  ForeignFolderAside(const ForeignFolderAside&) = delete;
  ForeignFolderAside& operator=(const ForeignFolderAside&) = delete;
  /// Deletes the folder moved aside if the target exists again (written by the command).
  void finish();

 private:
  std::filesystem::path target_, aside_;
};

/// Total contact loss of a wheel above which a run reports a warning [s].
inline constexpr double kContactLossWarning = 1e-3;
/// Peak contact force, as a multiple of the static load, above which a run
/// reports a warning: wheel flats and joints give 2–5, the elastic Hertz
/// contact is far exceeded at 10.
inline constexpr double kImpactFactorWarning = 10.0;

/// Warnings about a completed run (not failures), for stderr and summary.json
/// "warnings": a wheel out of contact for more than kContactLossWarning in total,
/// or a peak contact force above kImpactFactorWarning times the static load.
std::vector<std::string> run_warnings(const RunSummary& summary);

/// The summary document (summary.json): per-wheel results, run statistics,
/// conventions and the effective input.
nlohmann::ordered_json summary_json(const RunSummary& summary, const CaseSpec& spec,
                                    const nlohmann::ordered_json& effective_input, const std::string& case_file);

/// Writes the post-processing files (psd.csv, wavelet_local.csv) of a run, if any, into `folder`.
void write_postprocess_files(const OutputFolder& folder, const RunSummary& summary);
/// Same, into the existing folder `dir` (e.g. a case folder of `raildyn study`).
void write_postprocess_files(const std::filesystem::path& dir, const RunSummary& summary);

/// Writes a JSON document to a file (2-space indent, trailing newline).
/// @throws EnvironmentError if it cannot be created or written completely.
void write_json(const std::filesystem::path& file, const nlohmann::ordered_json& doc);

/// Writes `text` to a file as is (binary). @throws EnvironmentError if it
/// cannot be created or written completely (e.g. disk full), naming the
/// file and the system's reason.
void write_text_file(const std::filesystem::path& file, const std::string& text);

}  // namespace raildyn
