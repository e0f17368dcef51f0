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
  /// @throws std::runtime_error if the file cannot be created.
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

/// An output folder written under a temporary sibling name and moved into
/// place by commit(); without commit() the temporary folder is removed.
class OutputFolder {
 public:
  /// @throws InputError if `target` exists and `overwrite` is false.
  OutputFolder(std::filesystem::path target, bool overwrite);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// Path of a file inside the (temporary) folder.
  std::filesystem::path file(const std::string& name) const { return tmp_ / name; }
  /// Replaces the target by the completed folder.
  void commit();

 private:
  std::filesystem::path target_, tmp_;
  bool overwrite_ = false, committed_ = false;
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
void write_json(const std::filesystem::path& file, const nlohmann::ordered_json& doc);

/// Writes `text` to a file as is (binary). @throws std::runtime_error if it
/// cannot be created or written completely (e.g. disk full).
void write_text_file(const std::filesystem::path& file, const std::string& text);

}  // namespace raildyn
