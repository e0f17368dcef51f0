#pragma once
/// @file
/// `mpirun -np N raildyn study STUDY.toml -o OUT`: the cases of a parameter
/// study spread over MPI ranks (docs/input.md §10.5).
///
/// Every rank reads and validates the whole study (prepare_study()), so that an
/// input error stops every rank before anything runs. Rank 0 creates OUT
/// under its temporary name (OutputFolder) and tells the other ranks where it
/// is; the cases are dealt round-robin (rank r runs cases r, r + N, r + 2N, …,
/// each rank on its own `threads` worker threads) and every rank writes its
/// cases' folders cases/NNN/ itself, so OUT must be on a file system that all
/// ranks see (one machine, or a shared file system on a cluster). The ranks
/// send rank 0 what study.json keeps of each case (CBOR, doubles bit for bit);
/// rank 0 assembles study.csv and study.json with the same code as the
/// threaded run (io/study_writer.hpp), so both files are byte-identical to
/// `raildyn study --threads 1`, and renames the folder when complete.
///
/// Built only with MPI (CMake option RAILDYN_MPI, on if MPI is found); a
/// raildyn without MPI started by mpirun refuses to run (it would run the
/// whole study once per rank). Without mpirun nothing here is used and
/// `raildyn study` runs on threads only.

#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "raildyn/commands/study.hpp"

namespace raildyn {

/// True if this raildyn was built with MPI.
bool mpi_built();

/// True if the process was started by an MPI launcher (mpirun / mpiexec of
/// Open MPI or MPICH, srun with PMI/PMIx): OMPI_COMM_WORLD_SIZE, PMIX_RANK,
/// PMI_RANK or PMI_SIZE is set.
bool launched_by_mpi();

/// MPI_Init_thread (MPI_THREAD_FUNNELED: only the main thread calls MPI) in
/// the constructor, MPI_Finalize in the destructor; one per process.
class MpiSession {
 public:
  /// @throws InputError if raildyn was built without MPI.
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  int rank_ = 0, size_ = 1;
};

/// execute_study() over the ranks of `session` (see above); every rank must
/// call it with the same study and request. request.threads worker threads
/// per rank; request.progress (optional, rank 0 only) counts rank 0's own
/// cases. Returns the result on rank 0 (mpi_ranks set), an empty result on
/// the others.
/// @throws InputError (OUT exists without force, threads < 1: on every
/// rank), std::runtime_error (writing, a rank that cannot see OUT: on rank
/// 0; the other ranks return normally).
StudyResult execute_study_mpi(const MpiSession& session, const StudySpec& study, const StudyRequest& request);

}  // namespace raildyn
