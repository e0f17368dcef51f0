#pragma once
/// @file
/// The time series as an HDF5 file (`[output] format = "hdf5"`, docs/input.md
/// §4.8): OUT/timeseries.h5, for long runs and for h5py / MATLAB's h5read.
///
/// Layout (HDF5 1.8 file format, readable by any HDF5 ≥ 1.8):
///   /<channel>         one 1-D dataset of float64 per CSV column, with the
///                      same name (t_s, F_w1_N, midspan_a_m_per_s2, …), in
///                      full double precision (the CSV has 10 significant
///                      digits); chunked (8192 samples), growing as rows come.
///     @unit            the SI unit from the name suffix: "s", "N", "m",
///                      "m/s", "m/s^2" ("" if the name has none of these).
///   /@columns          the channel names in CSV column order, comma-separated.
///   /@summary_json     the summary document (summary.json) as a UTF-8 string,
///                      written by write_summary() after the run.
/// Strings are variable-length UTF-8 (h5py gives str, MATLAB h5readatt char).
///
/// The file is written inside an OutputFolder (result_writer.hpp), i.e. under
/// the temporary folder name, and appears in OUT only when the run completed.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "raildyn/simulation/case.hpp"

namespace raildyn {

/// True if this raildyn was built with HDF5 (CMake option RAILDYN_WITH_HDF5 and libhdf5-dev found).
bool hdf5_available();

/// SI unit of a raildyn channel from its name suffix: "t_s" → "s", "F_w1_N" →
/// "N", "zw_w1_m" → "m", "p_v_m_per_s" → "m/s", "p_a_m_per_s2" → "m/s^2",
/// "p_bending_moment_N_m" → "N m", "p_bending_stress_Pa" → "Pa"; "" if none.
std::string channel_unit(const std::string& channel);

/// Streams the recorded rows into an HDF5 file (layout above). Memory use is
/// one chunk of rows.
class Hdf5Recorder final : public Recorder {
 public:
  /// Creates (truncates) `file`. @throws EnvironmentError if it cannot be
  /// created or if raildyn was built without HDF5.
  explicit Hdf5Recorder(const std::filesystem::path& file);
  ~Hdf5Recorder() override;
  Hdf5Recorder(const Hdf5Recorder&) = delete;
  Hdf5Recorder& operator=(const Hdf5Recorder&) = delete;

  void begin(const std::vector<std::string>& channels) override;
  void record(const std::vector<double>& row) override;
  /// Writes the buffered rows (the file stays open for write_summary()).
  void end() override;
  /// Stores the summary document as the root attribute summary_json.
  void write_summary(const std::string& json_text);
  /// Flushes and closes the file; called by the destructor if not before.
  /// @throws EnvironmentError if writing fails (disk full).
  void close();
  long rows() const { return rows_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  long rows_ = 0;
};

}  // namespace raildyn
