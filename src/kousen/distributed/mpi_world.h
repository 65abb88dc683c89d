#pragma once
// The processes of an MPI launch (mpirun, srun): who this one is, and the few collective steps a
// distributed render needs. Only the main thread calls MPI (MPI_THREAD_FUNNELED).

#include <memory>
#include <string>
#include <vector>

namespace kousen {

class MpiWorld {
 public:
  // Initialises MPI when an MPI launcher started this process (Open MPI's, or a PMI/PMIx one
  // such as Slurm's srun); none otherwise, so that a plain `kousen render` never touches MPI.
  static std::unique_ptr<MpiWorld> ifLaunched(int& argc, char**& argv);
  ~MpiWorld();  // MPI_Finalize
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  // How many ranks share this rank's node (MPI_COMM_TYPE_SHARED).
  int localSize() const { return localSize_; }
  const std::string& host() const { return host_; }

  // Rank 0 gets every rank's `value`, by rank; the others get nothing.
  std::vector<std::string> gather(const std::string& value) const;

  // Ends every rank at once, with this exit status (MPI_Abort): for an error on one rank while
  // the others may be waiting for it.
  [[noreturn]] void abort(int status) const;

 private:
  MpiWorld() = default;
  int rank_ = 0, size_ = 1, localSize_ = 1;
  std::string host_;
};

}  // namespace kousen
