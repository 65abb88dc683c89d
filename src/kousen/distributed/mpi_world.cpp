#include "kousen/distributed/mpi_world.h"

#include <mpi.h>

#include <cstdio>
#include <cstdlib>

namespace kousen {

std::unique_ptr<MpiWorld> MpiWorld::ifLaunched(int& argc, char**& argv) {
  // Open MPI's mpirun sets OMPI_COMM_WORLD_SIZE; PMIx and PMI launchers (srun --mpi=pmix,
  // Hydra) set PMIX_RANK or PMI_RANK.
  if (!std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMIX_RANK") && !std::getenv("PMI_RANK"))
    return nullptr;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  if (provided < MPI_THREAD_FUNNELED) {
    // Rank 0 renders on other threads while its main thread calls MPI.
    std::fprintf(stderr,
                 "kousen: error: this MPI library cannot run with threads "
                 "(MPI_THREAD_FUNNELED)\n");
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  std::unique_ptr<MpiWorld> world(new MpiWorld);
  MPI_Comm_rank(MPI_COMM_WORLD, &world->rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &world->size_);
  MPI_Comm local;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &local);
  MPI_Comm_size(local, &world->localSize_);
  MPI_Comm_free(&local);
  char name[MPI_MAX_PROCESSOR_NAME];
  int length = 0;
  MPI_Get_processor_name(name, &length);
  world->host_.assign(name, size_t(length));
  return world;
}

MpiWorld::~MpiWorld() { MPI_Finalize(); }

std::vector<std::string> MpiWorld::gather(const std::string& value) const {
  const int length = int(value.size());
  std::vector<int> lengths(rank_ == 0 ? size_ : 0), offsets(lengths.size());
  MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::string all;
  for (size_t r = 0; r < lengths.size(); ++r) {
    offsets[r] = int(all.size());
    all.resize(all.size() + size_t(lengths[r]));
  }
  MPI_Gatherv(value.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR,
              0, MPI_COMM_WORLD);
  std::vector<std::string> values;
  for (size_t r = 0; r < lengths.size(); ++r)
    values.push_back(all.substr(size_t(offsets[r]), size_t(lengths[r])));
  return values;
}

void MpiWorld::abort(int status) const {
  MPI_Abort(MPI_COMM_WORLD, status);
  std::_Exit(status);  // MPI_Abort does not return; this only tells the compiler so
}

}  // namespace kousen
