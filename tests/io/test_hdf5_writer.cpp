// HDF5 time series ([output] format = "hdf5", io/hdf5_writer.hpp): written by
// the library and by `raildyn run`, read back with the HDF5 C API, compared
// with the CSV of the same run and with the values in memory.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../support/cases.hpp"
#include "../support/cli.hpp"
#include "raildyn/io/hdf5_writer.hpp"
#include "raildyn/io/result_writer.hpp"

#if defined(RAILDYN_HAVE_HDF5)
#include <hdf5.h>
#endif

namespace raildyn {
namespace {

namespace fs = std::filesystem;
using testing::diff_case;
using testing::flagship_dip;
using testing::MemoryRecorder;
using testing::read_text;
using testing::run_cli;
using testing::scratch;

TEST(Hdf5Writer, ChannelUnitFromTheNameSuffix) {
  EXPECT_EQ(channel_unit("t_s"), "s");
  EXPECT_EQ(channel_unit("F_w1_N"), "N");
  EXPECT_EQ(channel_unit("zr_w1_m"), "m");
  EXPECT_EQ(channel_unit("rail_dip_v_m_per_s"), "m/s");
  EXPECT_EQ(channel_unit("rail_dip_a_m_per_s2"), "m/s^2");
  EXPECT_EQ(channel_unit("mid_bending_moment_N_m"), "N m");
  EXPECT_EQ(channel_unit("mid_bending_stress_Pa"), "Pa");
  EXPECT_EQ(channel_unit("mid_pad_force_N"), "N");
  EXPECT_EQ(channel_unit("count"), "");
  EXPECT_EQ(channel_unit("_N"), "");  // a suffix alone is no name
}

#if defined(RAILDYN_HAVE_HDF5)

/// Forwards every call to two recorders.
class Tee final : public Recorder {
 public:
  Tee(Recorder& a, Recorder& b) : a_(a), b_(b) {}
  void begin(const std::vector<std::string>& c) override { a_.begin(c), b_.begin(c); }
  void record(const std::vector<double>& r) override { a_.record(r), b_.record(r); }
  void end() override { a_.end(), b_.end(); }

 private:
  Recorder &a_, &b_;
};

/// A file opened read-only with the HDF5 C API.
struct H5File {
  hid_t id;
  explicit H5File(const fs::path& p) : id(H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)) {}
  ~H5File() {
    if (id >= 0) H5Fclose(id);
  }
};

std::vector<double> read_dataset(hid_t file, const std::string& name) {
  const hid_t d = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  EXPECT_GE(d, 0) << name;
  if (d < 0) return {};
  const hid_t space = H5Dget_space(d);
  EXPECT_EQ(H5Sget_simple_extent_ndims(space), 1);
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space, &n, nullptr);
  std::vector<double> v(n);
  EXPECT_GE(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
  H5Sclose(space);
  H5Dclose(d);
  return v;
}

/// A scalar variable-length string attribute of `object` (a file or a dataset path).
std::string read_string_attribute(hid_t file, const std::string& object, const std::string& key) {
  const hid_t a = H5Aopen_by_name(file, object.c_str(), key.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  EXPECT_GE(a, 0) << object << "@" << key;
  if (a < 0) return {};
  const hid_t type = H5Aget_type(a);
  EXPECT_TRUE(H5Tis_variable_str(type) > 0);
  char* text = nullptr;
  const hid_t mem = H5Tcopy(H5T_C_S1);
  H5Tset_size(mem, H5T_VARIABLE);
  H5Tset_cset(mem, H5T_CSET_UTF8);
  EXPECT_GE(H5Aread(a, mem, &text), 0);
  std::string out = text ? text : "";
  H5free_memory(text);
  H5Tclose(mem);
  H5Tclose(type);
  H5Aclose(a);
  return out;
}

/// CSV text → header and rows of cells as text.
std::pair<std::vector<std::string>, std::vector<std::vector<std::string>>> csv_cells(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  auto split = [](const std::string& l) {
    std::vector<std::string> out;
    std::stringstream s(l);
    std::string cell;
    while (std::getline(s, cell, ',')) out.push_back(cell);
    return out;
  };
  std::getline(in, line);
  auto header = split(line);
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) rows.push_back(split(line));
  return {header, rows};
}

/// The flagship case (9001 rows: more than one 8192-row chunk) with a rail acceleration probe.
CaseSpec flagship_with_probe() {
  CaseSpec c = diff_case(100 / 3.6, 0.18);
  c.vehicle.position = 27.0;
  c.irregularities = {flagship_dip()};
  c.output.probes = {ProbeSpec{"rail_dip",
                               ProbeTarget::rail,
                               29.9,
                               {ProbeQuantity::displacement, ProbeQuantity::velocity, ProbeQuantity::acceleration}}};
  return c;
}

TEST(Hdf5Writer, DatasetsEqualTheRecordedValuesExactlyAndTheCsvToItsDigits) {
  const fs::path dir = scratch("h5_");
  const CaseSpec spec = flagship_with_probe();
  MemoryRecorder memory;
  {
    Hdf5Recorder h5(dir / "timeseries.h5");
    Tee tee(h5, memory);
    const RunSummary s = run(spec, &tee);
    EXPECT_EQ(h5.rows(), s.steps + 1);
    h5.write_summary(R"({"title": "tëst"})");
    h5.close();
  }
  {
    CsvRecorder csv(dir / "timeseries.csv");
    run(spec, &csv);
  }
  ASSERT_GT(memory.rows.size(), 8192u);  // crosses a chunk boundary
  H5File f(dir / "timeseries.h5");
  ASSERT_GE(f.id, 0);
  const auto [header, rows] = csv_cells(read_text(dir / "timeseries.csv"));
  ASSERT_EQ(header, memory.channels);
  std::string columns;
  for (const auto& c : header) columns += (columns.empty() ? "" : ",") + c;
  EXPECT_EQ(read_string_attribute(f.id, ".", "columns"), columns);
  EXPECT_EQ(read_string_attribute(f.id, ".", "summary_json"), R"({"title": "tëst"})");
  for (std::size_t k = 0; k < header.size(); ++k) {
    const std::vector<double> v = read_dataset(f.id, header[k]);
    ASSERT_EQ(v.size(), memory.rows.size()) << header[k];
    ASSERT_EQ(v.size(), rows.size()) << header[k];
    std::size_t exact = 0, text = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      exact += v[i] == memory.rows[i][k];
      text += fmt::format("{:.10g}", v[i]) == rows[i][k];
    }
    EXPECT_EQ(exact, v.size()) << header[k] << ": bit-identical to the values recorded";
    EXPECT_EQ(text, v.size()) << header[k] << ": the CSV cell is the HDF5 value to 10 digits";
    EXPECT_EQ(read_string_attribute(f.id, header[k], "unit"), channel_unit(header[k]));
  }
  EXPECT_EQ(read_string_attribute(f.id, "rail_dip_a_m_per_s2", "unit"), "m/s^2");
}

TEST(Hdf5Writer, RaildynRunWritesTimeseriesH5WithTheSummary) {
  const fs::path dir = scratch("h5_");
  const std::string flagship = std::string(RAILDYN_SOURCE_DIR) + "/examples/flagship_diff_dip.toml";
  const auto r = run_cli({"run", flagship, "-o", (dir / "out").string(), "-q", "--set", "output.format=hdf5", "--set",
                          "solver.distance=1 m"},
                         dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "timeseries.h5"));
  EXPECT_FALSE(fs::exists(dir / "out" / "timeseries.csv"));
  EXPECT_TRUE(testing::partial_folders(dir).empty());
  H5File f(dir / "out" / "timeseries.h5");
  ASSERT_GE(f.id, 0);
  const auto summary_file = nlohmann::json::parse(read_text(dir / "out" / "summary.json"));
  const auto summary_attr = nlohmann::json::parse(read_string_attribute(f.id, ".", "summary_json"));
  EXPECT_EQ(summary_attr, summary_file);
  EXPECT_EQ(summary_attr["input"]["output"]["format"], "hdf5");
  // P_max of summary.json is the maximum of the force over all steps (every = 1 here).
  const std::vector<double> force = read_dataset(f.id, "F_w1_N");
  ASSERT_EQ(force.size(), summary_file["steps"].get<std::size_t>() + 1);
  EXPECT_EQ(*std::max_element(force.begin(), force.end()), summary_file["wheels"]["w1"]["max_contact_force_N"]);
}

#endif  // RAILDYN_HAVE_HDF5

TEST(Hdf5Writer, UnknownFormatIsAnInputErrorAndWritesNothing) {
  const fs::path dir = scratch("h5_");
  const std::string flagship = std::string(RAILDYN_SOURCE_DIR) + "/examples/flagship_diff_dip.toml";
  const auto r = run_cli({"run", flagship, "-o", (dir / "out").string(), "--set", "output.format=netcdf"}, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("output.format = \"netcdf\": unknown value (valid: csv, hdf5)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace raildyn
