#include "raildyn/commands/study_mpi.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <vector>

#include "raildyn/core/error.hpp"
#include "raildyn/core/interrupt.hpp"
#include "raildyn/io/result_writer.hpp"

#if defined(RAILDYN_HAVE_MPI)
// The C API only: without these, Open MPI's and MPICH's mpi.h pull in their
// deprecated C++ bindings, which need libmpi_cxx.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace raildyn {

namespace {
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
}  // namespace

bool launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (const char* v = std::getenv(name); v && *v) return true;
  return false;
}

#if !defined(RAILDYN_HAVE_MPI)

bool mpi_built() { return false; }

MpiSession::MpiSession() {
  throw InputError(
      "this raildyn was built without MPI, so under mpirun every rank would run the whole study: run `raildyn "
      "study` without mpirun (it uses --threads), or rebuild with MPI (Debian libopenmpi-dev, CMake option "
      "RAILDYN_MPI=ON)");
}
MpiSession::~MpiSession() = default;

StudyResult execute_study_mpi(const MpiSession&, const StudySpec&, const StudyRequest&) {
  throw InputError("this raildyn was built without MPI");
}

#else

bool mpi_built() { return true; }

MpiSession::MpiSession() {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() { MPI_Finalize(); }

namespace {

/// A case's result as JSON, to be sent to rank 0 as CBOR (doubles, NaN and key order kept exactly).
json to_json(const StudyCaseResult& r) {
  json wheels = json::array();
  for (const WheelSummary& w : r.wheels)
    wheels.push_back(
        {w.name, w.static_force, w.max_force, w.min_force, w.time_of_max, w.x_of_max, w.impact_factor, w.contact_loss});
  return {{"status", static_cast<int>(r.status)},
          {"message", r.message},
          {"steps", r.steps},
          {"dofs", r.dofs},
          {"wheels", wheels},
          {"warnings", r.warnings},
          {"wheels_json", r.wheels_json},
          {"postprocess_json", r.postprocess_json},
          {"probes_json", r.probes_json}};
}

StudyCaseResult from_json(const json& j) {
  StudyCaseResult r;
  r.status = static_cast<CaseStatus>(j["status"].get<int>());
  r.message = j["message"].get<std::string>();
  r.steps = j["steps"].get<long>();
  r.dofs = j["dofs"].get<int>();
  for (const json& w : j["wheels"])
    r.wheels.push_back({w[0].get<std::string>(), w[1].get<double>(), w[2].get<double>(), w[3].get<double>(),
                        w[4].get<double>(), w[5].get<double>(), w[6].get<double>(), w[7].get<double>()});
  r.warnings = j["warnings"].get<std::vector<std::string> >();
  r.wheels_json = j["wheels_json"];
  r.postprocess_json = j["postprocess_json"];
  r.probes_json = j["probes_json"];
  return r;
}

/// Broadcasts a byte string from rank 0.
std::string broadcast(std::string text, int rank) {
  std::uint64_t n = text.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  if (rank != 0) text.assign(n, '\0');
  if (n > 0) MPI_Bcast(text.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
  return text;
}

/// Gathers every rank's byte string on rank 0 (in rank order); empty elsewhere.
std::vector<std::vector<std::uint8_t> > gather(const std::vector<std::uint8_t>& mine, int rank, int size) {
  if (mine.size() > static_cast<std::size_t>(INT32_MAX))
    throw std::runtime_error("raildyn study (MPI): a rank's results exceed 2 GB");
  const int n = static_cast<int>(mine.size());
  std::vector<int> counts(rank == 0 ? size : 0), offsets(rank == 0 ? size : 0);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<std::uint8_t> all;
  if (rank == 0) {
    long long total = 0;
    for (int r = 0; r < size; ++r) {
      offsets[r] = static_cast<int>(total);
      total += counts[r];
    }
    if (total > INT32_MAX) throw std::runtime_error("raildyn study (MPI): the results exceed 2 GB");
    all.resize(static_cast<std::size_t>(total));
  }
  MPI_Gatherv(mine.data(), n, MPI_BYTE, all.data(), counts.data(), offsets.data(), MPI_BYTE, 0, MPI_COMM_WORLD);
  std::vector<std::vector<std::uint8_t> > parts;
  if (rank == 0)
    for (int r = 0; r < size; ++r) parts.emplace_back(all.begin() + offsets[r], all.begin() + offsets[r] + counts[r]);
  return parts;
}

}  // namespace

StudyResult execute_study_mpi(const MpiSession& session, const StudySpec& study, const StudyRequest& request) {
  const int threads = request.threads;
  if (threads < 1) throw InputError(fmt::format("--threads {}: must be >= 1", threads));
  const int rank = session.rank(), size = session.size();

  // 1. Rank 0 creates OUT (temporary name) and broadcasts its path, or the error.
  std::optional<OutputFolder> folder;
  std::optional<RemoveOnForcedExit> cleanup;  // a second Ctrl-C on rank 0 leaves nothing behind
  std::string status;
  if (rank == 0) {
    try {
      folder.emplace(request.output, request.force);
      cleanup.emplace(folder->file("").string());
      fs::create_directories(folder->file("cases"));
      status = "ok " + folder->file("").string();
    } catch (const InputError& e) {
      status = std::string("input ") + e.what();
    } catch (const std::exception& e) {
      status = std::string("error ") + e.what();
    }
  }
  status = broadcast(status, rank);
  const std::size_t space = status.find(' ');
  const std::string kind = status.substr(0, space), detail = status.substr(space + 1);
  if (kind == "input") throw InputError(detail);
  if (kind != "ok") throw std::runtime_error(detail);
  const fs::path tmp = detail, cases_dir = tmp / "cases";

  // 2. Every rank runs its cases (round-robin) into the shared temporary folder.
  json mine = {{"rank", rank}, {"fatal", nullptr}, {"cases", json::array()}};
  try {
    if (!fs::is_directory(cases_dir))
      throw std::runtime_error(
          fmt::format("rank {} cannot see the output folder {}: the ranks of an MPI study need a "
                      "file system they all see",
                      rank, tmp.string()));
    std::vector<std::size_t> indices;
    for (std::size_t i = static_cast<std::size_t>(rank); i < study.cases.size(); i += static_cast<std::size_t>(size))
      indices.push_back(i);
    const json info = {{"mpi_rank", rank}, {"mpi_ranks", size}};
    const std::vector<StudyCaseResult> outcomes =
        run_study_cases(study, cases_dir, indices, threads, rank == 0 ? request.progress : nullptr, info);
    for (std::size_t k = 0; k < indices.size(); ++k)
      mine["cases"].push_back({{"case", indices[k]}, {"outcome", to_json(outcomes[k])}});
  } catch (const std::exception& e) {
    mine["fatal"] = e.what();
  }

  // 3. Rank 0 collects the outcomes (CBOR keeps doubles, NaN and key order exactly) and writes the tables.
  const std::vector<std::vector<std::uint8_t> > parts = gather(json::to_cbor(mine), rank, size);
  if (rank != 0) return {};
  StudyResult result;
  result.output = request.output;
  result.mpi_ranks = size;
  result.cases.resize(study.cases.size());
  std::vector<bool> seen(study.cases.size(), false);
  std::string fatal;
  for (const auto& bytes : parts) {
    const json part = json::from_cbor(bytes);
    if (!part["fatal"].is_null() && fatal.empty())
      fatal = fmt::format("rank {}: {}", part["rank"].get<int>(), part["fatal"].get<std::string>());
    for (const json& c : part["cases"]) {
      const std::size_t i = c["case"].get<std::size_t>();
      result.cases.at(i) = from_json(c["outcome"]);
      seen[i] = true;
    }
  }
  if (!fatal.empty()) throw std::runtime_error(fatal);
  for (std::size_t i = 0; i < seen.size(); ++i)
    if (!seen[i]) throw std::logic_error(fmt::format("raildyn study (MPI): no result for case {}", i));
  read_case_psds(cases_dir, study, result);  // Monte-Carlo: every rank's psd.csv, on the shared file system
  write_study_tables(tmp, study, result);
  folder->commit();
  return result;
}

#endif

}  // namespace raildyn
