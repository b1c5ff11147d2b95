/// \file mpi_session.cpp
#include "parallel/mpi_session.hpp"

#include <mpi.h>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "parallel/checkpoint.hpp"
#include "parallel/mpi_domain.hpp"
#include "parallel/snapshot_writer.hpp"

namespace reefsph {

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE", "SLURM_PROCID"})
    if (std::getenv(v)) return true;
  return false;
}

MpiSession::MpiSession(int& argc, char**& argv) {
  if (!launched_by_mpi()) return;
  int provided = 0;
  if (MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
    throw std::runtime_error("MPI_Init_thread failed");
  active_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node);
  MPI_Comm_size(node, &local_size_);
  MPI_Comm_free(&node);
  if (provided < MPI_THREAD_FUNNELED) {
    if (rank_ == 0) std::fputs("reefsph: error: the MPI library does not provide MPI_THREAD_FUNNELED\n", stderr);
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
}

MpiSession::~MpiSession() {
  if (active_) MPI_Finalize();
}

std::unique_ptr<Domain> MpiSession::make_domain(const Scene& scene) const {
  if (!active_) return std::make_unique<SerialDomain>();
  return std::make_unique<MpiDomain>(MPI_COMM_WORLD, scene.parallel);
}

std::unique_ptr<SnapshotWriter> MpiSession::make_snapshot_writer(const std::filesystem::path& dir,
                                                                 std::optional<std::size_t> resume_from,
                                                                 const std::string& stem) const {
  return std::make_unique<SnapshotWriter>(dir, active_ ? MPI_COMM_WORLD : MPI_COMM_NULL, resume_from, stem);
}

std::unique_ptr<CheckpointWriter> MpiSession::make_checkpoint_writer(const std::filesystem::path& dir) const {
  return std::make_unique<CheckpointWriter>(dir, active_ ? MPI_COMM_WORLD : MPI_COMM_NULL);
}

void MpiSession::abort(int code) const {
  if (active_) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

}  // namespace reefsph
