#include "raildyn/io/hdf5_writer.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "raildyn/core/error.hpp"

#if defined(RAILDYN_HAVE_HDF5)
#include <hdf5.h>
#endif

namespace raildyn {

namespace fs = std::filesystem;

std::string channel_unit(const std::string& channel) {
  auto ends = [&](const std::string& suffix) {
    return channel.size() > suffix.size() &&
           channel.compare(channel.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  // Longest suffix first: "_m_per_s2" before "_m_per_s" before "_s", "_N_m" before "_m".
  if (ends("_m_per_s2")) return "m/s^2";
  if (ends("_m_per_s")) return "m/s";
  if (ends("_N_m")) return "N m";
  if (ends("_Pa")) return "Pa";
  if (ends("_N")) return "N";
  if (ends("_m")) return "m";
  if (ends("_s")) return "s";
  return "";
}

#if defined(RAILDYN_HAVE_HDF5)

bool hdf5_available() { return true; }

namespace {

constexpr hsize_t kChunk = 8192;  // samples per chunk and per write

/// Silences HDF5's automatic error-stack printing while raildyn reports the error itself.
class QuietErrors {
 public:
  QuietErrors() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

/// Closes an HDF5 identifier with `close` at the end of the scope.
struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  ~Handle() {
    if (id >= 0) close(id);
  }
};

}  // namespace

struct Hdf5Recorder::Impl {
  std::string name;  // file name, for messages
  hid_t file = -1;
  std::vector<hid_t> datasets;
  std::vector<std::vector<double>> buffer;  // per channel, up to kChunk values
  hsize_t written = 0;                      // rows in the datasets

  void check(herr_t status, const char* what) const {
    if (status < 0) throw EnvironmentError(fmt::format("writing {} failed ({}; disk full?)", name, what));
  }
  hid_t check_id(hid_t id, const char* what) const {
    if (id < 0) throw EnvironmentError(fmt::format("writing {} failed ({}; disk full?)", name, what));
    return id;
  }

  /// A scalar variable-length UTF-8 string attribute on `object`.
  void string_attribute(hid_t object, const char* key, const std::string& value) const {
    Handle type{check_id(H5Tcopy(H5T_C_S1), "string type"), H5Tclose};
    check(H5Tset_size(type.id, H5T_VARIABLE), "string type");
    check(H5Tset_cset(type.id, H5T_CSET_UTF8), "string type");
    Handle space{check_id(H5Screate(H5S_SCALAR), "attribute space"), H5Sclose};
    Handle attr{check_id(H5Acreate2(object, key, type.id, space.id, H5P_DEFAULT, H5P_DEFAULT), key), H5Aclose};
    const char* text = value.c_str();
    check(H5Awrite(attr.id, type.id, &text), key);
  }

  void flush() {
    const hsize_t n = buffer.empty() ? 0 : buffer[0].size();
    if (n == 0) return;
    const hsize_t size = written + n;
    Handle memory{check_id(H5Screate_simple(1, &n, nullptr), "memory space"), H5Sclose};
    for (std::size_t k = 0; k < datasets.size(); ++k) {
      check(H5Dset_extent(datasets[k], &size), "extending a dataset");
      Handle space{check_id(H5Dget_space(datasets[k]), "dataset space"), H5Sclose};
      check(H5Sselect_hyperslab(space.id, H5S_SELECT_SET, &written, nullptr, &n, nullptr), "selection");
      check(H5Dwrite(datasets[k], H5T_NATIVE_DOUBLE, memory.id, space.id, H5P_DEFAULT, buffer[k].data()),
            "writing a dataset");
      buffer[k].clear();
    }
    written = size;
  }

  /// Closes everything; returns false if HDF5 reported an error.
  bool close_all() {
    bool ok = true;
    for (hid_t d : datasets) ok = H5Dclose(d) >= 0 && ok;
    datasets.clear();
    if (file >= 0) ok = H5Fclose(file) >= 0 && ok;
    file = -1;
    return ok;
  }
};

Hdf5Recorder::Hdf5Recorder(const fs::path& file) : impl_(std::make_unique<Impl>()) {
  QuietErrors quiet;
  impl_->name = file.filename().string();
  // HDF5 1.8 file format (readable by MATLAB and any HDF5 >= 1.8); the link
  // creation order is tracked and indexed (= CSV column order, for readers
  // that iterate by creation order; h5py's keys() sorts by name).
  Handle fcpl{H5Pcreate(H5P_FILE_CREATE), H5Pclose};
  Handle fapl{H5Pcreate(H5P_FILE_ACCESS), H5Pclose};
  if (fcpl.id < 0 || fapl.id < 0 ||
      H5Pset_link_creation_order(fcpl.id, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED) < 0 ||
      H5Pset_libver_bounds(fapl.id, H5F_LIBVER_V18, H5F_LIBVER_V18) < 0)
    throw std::runtime_error(fmt::format("cannot create {} (HDF5 property lists)", file.string()));
  impl_->file = H5Fcreate(file.c_str(), H5F_ACC_TRUNC, fcpl.id, fapl.id);
  if (impl_->file < 0) throw EnvironmentError(fmt::format("cannot create {}", file.string()));
}

Hdf5Recorder::~Hdf5Recorder() {
  QuietErrors quiet;
  impl_->close_all();
}

void Hdf5Recorder::begin(const std::vector<std::string>& channels) {
  QuietErrors quiet;
  Impl& m = *impl_;
  const hsize_t zero = 0, unlimited = H5S_UNLIMITED;
  Handle space{m.check_id(H5Screate_simple(1, &zero, &unlimited), "dataset space"), H5Sclose};
  Handle dcpl{m.check_id(H5Pcreate(H5P_DATASET_CREATE), "dataset properties"), H5Pclose};
  m.check(H5Pset_chunk(dcpl.id, 1, &kChunk), "chunking");
  std::string columns;
  for (const std::string& c : channels) {
    if (c.empty() || c.find('/') != std::string::npos || c == ".")
      throw std::runtime_error(fmt::format("{}: channel '{}' is not a valid HDF5 dataset name", m.name, c));
    const hid_t d = H5Dcreate2(m.file, c.c_str(), H5T_IEEE_F64LE, space.id, H5P_DEFAULT, dcpl.id, H5P_DEFAULT);
    m.check_id(d, "creating a dataset");
    m.datasets.push_back(d);
    m.string_attribute(d, "unit", channel_unit(c));
    columns += (columns.empty() ? "" : ",") + c;
  }
  m.string_attribute(m.file, "columns", columns);
  m.buffer.assign(channels.size(), {});
  for (auto& b : m.buffer) b.reserve(kChunk);
}

void Hdf5Recorder::record(const std::vector<double>& row) {
  Impl& m = *impl_;
  if (row.size() != m.buffer.size())
    throw std::logic_error(fmt::format("{}: row of {} values for {} channels", m.name, row.size(), m.buffer.size()));
  for (std::size_t k = 0; k < row.size(); ++k) m.buffer[k].push_back(row[k]);
  ++rows_;
  if (!m.buffer.empty() && m.buffer[0].size() == kChunk) {
    QuietErrors quiet;
    m.flush();
  }
}

void Hdf5Recorder::end() {
  QuietErrors quiet;
  impl_->flush();
  impl_->check(H5Fflush(impl_->file, H5F_SCOPE_LOCAL), "flush");
}

void Hdf5Recorder::write_summary(const std::string& json_text) {
  QuietErrors quiet;
  impl_->string_attribute(impl_->file, "summary_json", json_text);
}

void Hdf5Recorder::close() {
  QuietErrors quiet;
  impl_->flush();
  if (!impl_->close_all()) throw EnvironmentError(fmt::format("writing {} failed (disk full?)", impl_->name));
}

#else  // built without HDF5

bool hdf5_available() { return false; }

struct Hdf5Recorder::Impl {};

Hdf5Recorder::Hdf5Recorder(const fs::path& file) {
  throw EnvironmentError(
      fmt::format("{}: this raildyn was built without HDF5 (install libhdf5-dev and rebuild)", file.string()));
}
Hdf5Recorder::~Hdf5Recorder() = default;
void Hdf5Recorder::begin(const std::vector<std::string>&) {}
void Hdf5Recorder::record(const std::vector<double>&) {}
void Hdf5Recorder::end() {}
void Hdf5Recorder::write_summary(const std::string&) {}
void Hdf5Recorder::close() {}

#endif

}  // namespace raildyn
