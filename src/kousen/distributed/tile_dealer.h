#pragma once
// A render spread over MPI ranks. Rank 0 owns the film and runs the passes (renderPasses); in
// each pass it deals the tiles out on demand — to the other ranks, which ask for more as they
// finish, and to its own workers — so that fast and slow nodes balance without a static split.
// A tile travels with its pixels' sums and counts and comes back with more samples added in
// index order, so the image is bit for bit the one-process image, for any number of ranks and
// through checkpoints made with any other number.

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "kousen/distributed/mpi_world.h"
#include "kousen/render/renderer.h"

namespace kousen {

class TileDealer {
 public:
  // `stop` is the cancel flag of `job` (rank 0's): the dealer raises it when `interrupt` is
  // raised (a signal here) or another rank reports that it was interrupted.
  TileDealer(const MpiWorld& world, const Camera& camera, const Integrator& integrator,
             const RenderJob& job, Film& film, RenderProgress* progress, std::atomic<bool>& stop,
             const std::atomic<bool>& interrupt);
  ~TileDealer();

  // One pass (a PassFunction): every tile of the job up to `end` samples a pixel; its fixed cost
  // is the wall time rank 0 spent on the pass's messages.
  PassResult pass(uint32_t end);

  // Tells every other rank the render is over. False when some rank's tiles never came back
  // after a stop (a rank died): the ranks are then past an orderly end (MPI_Abort them).
  bool finish();

  // What dealing cost: CPU seconds (of the threads doing it) spent on messages (receiving, packing,
  // unpacking, sending) by rank 0 and by the other ranks together; the seconds rank 0's workers and
  // the other ranks (together) waited for tiles; the messages, and the tiles dealt.
  struct Overhead {
    double rank0Seconds = 0, othersSeconds = 0, rank0IdleSeconds = 0, othersIdleSeconds = 0;
    uint64_t messages = 0, tiles = 0;
  };
  const Overhead& overhead() const { return overhead_; }

  // The rank that was interrupted first and its signal, when another rank stopped the render.
  int interruptedRank() const { return interruptedRank_; }
  int interruptSignal() const { return interruptSignal_; }

 private:
  std::vector<int> take(size_t count);
  void deal(int rank, uint32_t end, int threads);
  void completeSends(bool wait);

  const MpiWorld& world_;
  const Camera& camera_;
  const Integrator& integrator_;
  const RenderJob& job_;
  Film& film_;
  RenderProgress* progress_;
  std::atomic<bool>& stop_;
  const std::atomic<bool>& interrupt_;
  const std::vector<int> tiles_;

  std::mutex queueMutex_;
  std::vector<int> queue_;  // the pass's tiles not dealt yet, the next at the back
  size_t inFlight_ = 0;     // tiles at other ranks
  struct Waiting {
    int rank, threads;
  };
  std::vector<Waiting> waiting_;  // requests no tile was left for (answered next pass, or done)
  struct Send;
  std::vector<std::unique_ptr<Send>> sends_;  // batches on their way
  bool lost_ = false;
  Overhead overhead_;
  std::vector<double> secondsPerSample_;  // each rank's last batch: seconds a pixel sample
  uint32_t passStart_ = 0;                // the samples a pixel had before this pass
  int interruptedRank_ = -1, interruptSignal_ = 0;
};

// Every other rank: renders the tiles rank 0 deals, with job.threads workers, until it says the
// render is over. A signal here (job.cancel) ends the tiles under way early and is reported to
// rank 0 with them, which stops the render.
// `signal` names the signal that raised job.cancel.
void serveTiles(const Camera& camera, const Integrator& integrator, const RenderJob& job,
                const std::function<int()>& signal);

}  // namespace kousen
