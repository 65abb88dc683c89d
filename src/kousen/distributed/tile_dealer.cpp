#include "kousen/distributed/tile_dealer.h"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <thread>
#include <type_traits>
#include <utility>

#include "kousen/util/parallel.h"

namespace kousen {

namespace {

// Messages, each a vector of 32-bit words:
//   request  rank → 0: threads
//   result   rank → 0: threads, signal, ray counts, samples added, nanoseconds spent on the
//            last batch's messages, waiting for it and rendering it, tiles — and a request
//   batch    0 → rank: end, tiles
//   done     0 → rank: nothing
// where tiles = count, then per tile its index and per pixel r, g, b and the sample count.
enum Tag : int { kRequest = 1, kResult, kBatch, kDone };

// Requests a rank keeps open: its next batch is on its way while it renders this one.
constexpr int kAsked = 2;

// What a batch should take to render: long enough that rank 0's answer (it polls every 0.25 to
// 2 ms) arrives while the rank renders its other batch, and that messages stay rare; a batch of
// a one-sample pass of two tiles a thread took about a millisecond, and left ranks waiting.
constexpr double kBatchSeconds = 0.0075;

// After a stop, how long rank 0 waits without hearing from any rank before it gives up the tiles
// out there (a rank that died never answers): a signalled rank answers within a sample, one that
// was not within its batches (7.5 ms each), and mpirun follows the SIGTERM it sends on a rank's
// death by a SIGKILL within about a second.
constexpr double kGraceSeconds = 0.25;

// The CPU time of this thread: what messages cost, without the time another process had the
// core (ranks oversubscribing the cores are descheduled at any moment).
uint64_t threadCpuNanoseconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return uint64_t(t.tv_sec) * 1000000000u + uint64_t(t.tv_nsec);
}

// `job` for renderTiles inside withWorkers(job.threads): the arena's workers, not a new arena.
RenderJob withinArena(const RenderJob& job) {
  RenderJob j = job;
  j.threads = 0;
  return j;
}

struct Writer {
  std::vector<uint32_t> words;
  void u32(uint32_t v) { words.push_back(v); }
  void u64(uint64_t v) { words.insert(words.end(), {uint32_t(v), uint32_t(v >> 32)}); }
};

struct Reader {
  const std::vector<uint32_t>& words;
  size_t at = 0;
  uint32_t u32() {
    if (at >= words.size()) throw std::runtime_error("MPI: a message ended early");
    return words[at++];
  }
  uint64_t u64() {
    const uint64_t lo = u32();
    return lo | uint64_t(u32()) << 32;
  }
};

// A tile's pixels row by row: the rows' sums (three floats a pixel), their counts, then the
// film's other values (Film::extraStride a pixel), copied a row at a time (a word at a time,
// packing was most of the messages' cost).
void packTiles(Writer& out, const RenderJob& job, const Film& film, std::span<const int> tiles) {
  const size_t perPixel = 4 + size_t(film.extraStride());
  size_t words = 1;
  for (int tile : tiles) words += 1 + perPixel * tileRect(job, tile).size();
  out.words.reserve(out.words.size() + words);
  out.u32(uint32_t(tiles.size()));
  for (int tile : tiles) {
    out.u32(uint32_t(tile));
    const PixelRect r = tileRect(job, tile);
    const size_t n = size_t(r.x1 - r.x0);
    for (int y = r.y0; y < r.y1; ++y) {
      const size_t i = size_t(y) * size_t(job.width) + size_t(r.x0), at = out.words.size();
      out.words.resize(at + perPixel * n);
      std::memcpy(&out.words[at], &film.sum[i], n * sizeof(Rgb));
      std::memcpy(&out.words[at + 3 * n], &film.samples[i], n * sizeof(uint32_t));
      if (perPixel > 4)
        std::memcpy(&out.words[at + 4 * n], film.extraOf(i), (perPixel - 4) * n * sizeof(float));
    }
  }
}

std::vector<int> unpackTiles(Reader& in, const RenderJob& job, Film& film) {
  static_assert(sizeof(Rgb) == 3 * sizeof(uint32_t) && std::is_trivially_copyable_v<Rgb>);
  const size_t perPixel = 4 + size_t(film.extraStride());
  std::vector<int> tiles(in.u32());
  const int count = TileSet::tilesX(job.width) * TileSet::tilesY(job.height);
  for (int& tile : tiles) {
    tile = int(in.u32());
    if (tile < 0 || tile >= count) throw std::runtime_error("MPI: a message names no tile");
    const PixelRect r = tileRect(job, tile);
    const size_t n = size_t(r.x1 - r.x0);
    for (int y = r.y0; y < r.y1; ++y) {
      if (in.at + perPixel * n > in.words.size())
        throw std::runtime_error("MPI: a message ended early");
      const size_t i = size_t(y) * size_t(job.width) + size_t(r.x0);
      std::memcpy(static_cast<void*>(&film.sum[i]), &in.words[in.at], n * sizeof(Rgb));
      std::memcpy(&film.samples[i], &in.words[in.at + 3 * n], n * sizeof(uint32_t));
      if (perPixel > 4)
        std::memcpy(film.extraOf(i), &in.words[in.at + 4 * n], (perPixel - 4) * n * sizeof(float));
      in.at += perPixel * n;
    }
  }
  return tiles;
}

void packCounts(Writer& out, const RayCounts& c) {
  for (uint64_t v : {c.camera, c.shadow, c.reflection, c.refraction, c.transparency,
                     c.truncatedTrees, c.nonFiniteSamples})
    out.u64(v);
}

RayCounts unpackCounts(Reader& in) {
  RayCounts c;
  for (uint64_t* v : {&c.camera, &c.shadow, &c.reflection, &c.refraction, &c.transparency,
                      &c.truncatedTrees, &c.nonFiniteSamples})
    *v = in.u64();
  return c;
}

// Waits for messages from `source` (or any rank) by polling with sleeps rather than in a
// blocking call: Open MPI spins in those, and a rank shares its core with a worker (rank 0 with
// its own, mpirun binding both to one core). The sleeps grow while nothing comes, up to 2 ms:
// at 200 µs flat, rank 0's wake-ups cost its worker 10 % of a 1-thread render.
class Poller {
 public:
  explicit Poller(int source) : source_(source) {}
  bool poll(MPI_Status& status) {
    int flag = 0;
    MPI_Iprobe(source_, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (flag) {
      sleep_ = kShortest;
      return true;
    }
    std::this_thread::sleep_for(sleep_);
    sleep_ = std::min(2 * sleep_, kLongest);
    return false;
  }

 private:
  static constexpr std::chrono::microseconds kShortest{250}, kLongest{2000};
  int source_;
  std::chrono::microseconds sleep_ = kShortest;
};

std::vector<uint32_t> receive(const MPI_Status& status) {
  int count = 0;
  MPI_Get_count(&status, MPI_UINT32_T, &count);
  std::vector<uint32_t> words(static_cast<size_t>(count));
  MPI_Recv(words.data(), count, MPI_UINT32_T, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return words;
}

void send(const Writer& out, int rank, Tag tag) {
  MPI_Send(out.words.data(), int(out.words.size()), MPI_UINT32_T, rank, tag, MPI_COMM_WORLD);
}

}  // namespace

// A batch being sent without blocking rank 0 (a large one waits until its rank, still busy
// with its last batch, takes it).
struct TileDealer::Send {
  Writer message;
  MPI_Request request = MPI_REQUEST_NULL;
};

TileDealer::TileDealer(const MpiWorld& world, const Camera& camera, const Integrator& integrator,
                       const RenderJob& job, Film& film, RenderProgress* progress,
                       std::atomic<bool>& stop, const std::atomic<bool>& interrupt)
    : world_(world),
      camera_(camera),
      integrator_(integrator),
      job_(job),
      film_(film),
      progress_(progress),
      stop_(stop),
      interrupt_(interrupt),
      tiles_(tilesOf(job)),
      secondsPerSample_(size_t(world.size()), 0.0) {}

TileDealer::~TileDealer() = default;

std::vector<int> TileDealer::take(size_t count) {
  std::lock_guard lock(queueMutex_);
  if (stop_) queue_.clear();
  std::vector<int> batch;
  while (batch.size() < count && !queue_.empty()) {
    batch.push_back(queue_.back());
    queue_.pop_back();
  }
  return batch;
}

// A batch for `rank` (of `threads` workers): two tiles a worker, fewer near the pass's end so
// that the last tiles are spread; or, with none left, the request waits.
void TileDealer::deal(int rank, uint32_t end, int threads) {
  size_t left;
  {
    std::lock_guard lock(queueMutex_);
    left = queue_.size();
  }
  // Two tiles a thread until the rank's speed is known; then kBatchSeconds' worth. Fewer near
  // the pass's end, so that the last tiles are spread.
  size_t count = 2 * size_t(threads);
  const double perTile = secondsPerSample_[size_t(rank)] * TileSet::kTile * TileSet::kTile *
                         double(end - std::min(end, passStart_));
  if (perTile > 0) count = size_t(std::clamp(kBatchSeconds / perTile, 1.0, 64.0 * threads));
  count = std::max<size_t>(1, std::min(count, left / (2 * size_t(world_.size()))));
  const std::vector<int> batch = take(count);
  if (batch.empty()) {
    waiting_.push_back({rank, threads});
    return;
  }
  auto s = std::make_unique<Send>();
  s->message.u32(end);
  packTiles(s->message, job_, film_, batch);
  MPI_Isend(s->message.words.data(), int(s->message.words.size()), MPI_UINT32_T, rank, kBatch,
            MPI_COMM_WORLD, &s->request);
  sends_.push_back(std::move(s));
  inFlight_ += batch.size();
  overhead_.tiles += batch.size();
}

void TileDealer::completeSends(bool wait) {
  std::erase_if(sends_, [&](const std::unique_ptr<Send>& s) {
    int done = 0;
    if (wait)
      MPI_Wait(&s->request, MPI_STATUS_IGNORE), done = 1;
    else
      MPI_Test(&s->request, &done, MPI_STATUS_IGNORE);
    return done != 0;
  });
}

PassResult TileDealer::pass(uint32_t end) {
  double dealing = 0;  // wall seconds on messages: with a transfer's wait, unlike the CPU time
  {
    std::lock_guard lock(queueMutex_);
    queue_.assign(tiles_.rbegin(), tiles_.rend());  // dealt in row-major order
  }
  // An interrupt while the last pass's checkpoint or preview was written: no new pass.
  if (interrupt_) stop_ = true;
  if (stop_) return {};
  // Rank 0's own workers take from the same queue.
  RayCounts total, local;
  std::atomic<bool> localDone{false};
  std::atomic<int64_t> localDoneAt{0};  // steady_clock ticks
  std::exception_ptr ownError;
  std::thread own([&] {
    try {
      withWorkers(job_.threads, [&] {
        const RenderJob inArena = withinArena(job_);
        const size_t count = 2 * size_t(std::max(1, job_.threads));
        for (std::vector<int> batch; !(batch = take(count)).empty();)
          local += renderTiles(camera_, integrator_, inArena, film_, batch, end, progress_);
      });
    } catch (...) {
      ownError = std::current_exception();
      stop_ = true;
    }
    localDoneAt = std::chrono::steady_clock::now().time_since_epoch().count();
    localDone = true;
  });
  // Whatever ends this pass, the own thread is joined first (a joinable std::thread destroyed
  // would end the process), stopped first when something went wrong here.
  struct Joiner {
    std::thread& thread;
    std::atomic<bool>& stop;
    ~Joiner() {
      if (thread.joinable()) {
        stop = true;
        thread.join();
      }
    }
  } joiner{own, stop_};
  std::vector<Waiting> waiting;
  std::swap(waiting, waiting_);
  for (const Waiting& w : waiting) deal(w.rank, end, w.threads);

  using Clock = std::chrono::steady_clock;
  Clock::time_point lastHeard{};  // after a stop: when a rank last answered
  Poller poller(MPI_ANY_SOURCE);
  while (!localDone || inFlight_ > 0) {
    if (interrupt_ && !stop_) stop_ = true;
    if (stop_ && lastHeard == Clock::time_point{}) lastHeard = Clock::now();
    if (stop_ && inFlight_ > 0 &&
        std::chrono::duration<double>(Clock::now() - lastHeard).count() > kGraceSeconds) {
      lost_ = true;  // the tiles out there stay as they were before this pass
      break;
    }
    completeSends(false);
    MPI_Status status;
    if (!poller.poll(status)) continue;
    const uint64_t handling = threadCpuNanoseconds();
    const auto handlingStart = Clock::now();
    const std::vector<uint32_t> message = receive(status);
    if (stop_) lastHeard = Clock::now();  // still answering: a large result takes its time
    Reader in{message};
    const int threads = int(in.u32());
    ++overhead_.messages;
    if (status.MPI_TAG == kResult) {
      const int signal = int(in.u32());
      total += unpackCounts(in);
      const uint64_t added = in.u64();
      overhead_.othersSeconds += double(in.u64()) * 1e-9;
      overhead_.othersIdleSeconds += double(in.u64()) * 1e-9;
      const double rendering = double(in.u64()) * 1e-9;
      if (added > 0) secondsPerSample_[size_t(status.MPI_SOURCE)] = rendering / double(added);
      inFlight_ -= unpackTiles(in, job_, film_).size();
      if (progress_) progress_->samplesDone += added;
      if (signal && !stop_) {
        interruptedRank_ = status.MPI_SOURCE, interruptSignal_ = signal;
        stop_ = true;
      }
    }
    deal(status.MPI_SOURCE, end, threads);  // a result asks for the next batch
    overhead_.rank0Seconds += double(threadCpuNanoseconds() - handling) * 1e-9;
    dealing += std::chrono::duration<double>(Clock::now() - handlingStart).count();
  }
  own.join();
  if (ownError) std::rethrow_exception(ownError);
  passStart_ = end;
  overhead_.rank0IdleSeconds += std::chrono::duration<double>(Clock::now().time_since_epoch() -
                                                              Clock::duration(localDoneAt.load()))
                                    .count();
  total += local;
  return {total, dealing};
}

bool TileDealer::finish() {
  if (lost_) {
    // The ranks are about to be aborted: a send still pending may be read by MPI until then,
    // so its buffer must outlive this dealer.
    for (std::unique_ptr<Send>& s : sends_) static_cast<void>(s.release());
    return false;
  }
  completeSends(true);
  // Every other rank has kAsked requests open, answered now or as they arrive.
  size_t open = size_t(world_.size() - 1) * kAsked;
  const Writer none;
  for (const Waiting& w : waiting_) send(none, w.rank, kDone), --open;
  waiting_.clear();
  for (Poller poller(MPI_ANY_SOURCE); open > 0;) {
    MPI_Status status;
    if (!poller.poll(status)) continue;
    receive(status);
    send(none, status.MPI_SOURCE, kDone);
    --open;
  }
  return true;
}

namespace {

// Renders the batches of one rank on a thread of its own, in one arena of job.threads workers for
// the whole render (an arena a batch cost a 1-thread rank several per cent: a batch of a
// one-sample pass is about a millisecond), while the main thread keeps MPI going.
class BatchRenderer {
 public:
  BatchRenderer(const Camera& camera, const Integrator& integrator, const RenderJob& job,
                Film& film)
      : camera_(camera), integrator_(integrator), job_(job), film_(film), thread_([this] {
          run();
        }) {}
  ~BatchRenderer() {
    {
      std::lock_guard lock(mutex_);
      quit_ = true;
    }
    changed_.notify_all();
    thread_.join();
  }

  void start(std::vector<int> tiles, uint32_t end) {
    {
      std::lock_guard lock(mutex_);
      tiles_ = std::move(tiles), end_ = end, busy_ = true;
    }
    changed_.notify_all();
  }
  // Waits at most `timeout` for the batch; true once it is rendered.
  bool waitFor(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return !busy_; });
  }
  // Waits for the batch; rethrows what its rendering threw.
  void wait() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return !busy_; });
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  }
  const std::vector<int>& tiles() const { return tiles_; }
  const RayCounts& counts() const { return counts_; }
  uint64_t added() const { return added_; }
  uint64_t renderNanoseconds() const { return renderNanoseconds_; }

 private:
  void run() {
    withWorkers(job_.threads, [&] {
      const RenderJob inArena = withinArena(job_);
      for (std::unique_lock lock(mutex_);;) {
        changed_.wait(lock, [&] { return quit_ || busy_; });
        if (quit_) return;
        lock.unlock();
        RenderProgress done;
        RayCounts counts;
        std::exception_ptr error;
        const auto start = std::chrono::steady_clock::now();
        try {
          counts = renderTiles(camera_, integrator_, inArena, film_, tiles_, end_, &done);
        } catch (...) {
          error = std::current_exception();
        }
        const auto spent = std::chrono::steady_clock::now() - start;
        lock.lock();
        counts_ = counts, added_ = done.samplesDone, busy_ = false, error_ = error;
        renderNanoseconds_ =
            uint64_t(std::chrono::duration_cast<std::chrono::nanoseconds>(spent).count());
        changed_.notify_all();
      }
    });
  }

  const Camera& camera_;
  const Integrator& integrator_;
  const RenderJob& job_;
  Film& film_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<int> tiles_;
  uint32_t end_ = 0;
  bool busy_ = false, quit_ = false;
  RayCounts counts_;
  uint64_t added_ = 0, renderNanoseconds_ = 0;
  std::exception_ptr error_;
  std::thread thread_;  // last: it starts once the rest is ready
};

}  // namespace

void serveTiles(const Camera& camera, const Integrator& integrator, const RenderJob& job,
                const std::function<int()>& signal) {
  Film film(job.width, job.height, job.layers);
  const uint32_t threads = uint32_t(std::max(1, job.threads));
  Writer request;
  request.u32(threads);
  for (int i = 0; i < kAsked; ++i) send(request, 0, kRequest);
  // The last result, sent without waiting for rank 0 to take it: a large message goes in
  // pieces that need this side's MPI calls, made while the next batch renders.
  Writer result;
  MPI_Request sending = MPI_REQUEST_NULL;
  Poller poller(0);
  using Clock = std::chrono::steady_clock;
  // CPU nanoseconds of this thread receiving and unpacking a batch and packing its result.
  uint64_t messaging = 0;
  auto since = [](Clock::time_point t) {
    return uint64_t(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t).count());
  };
  uint64_t waiting = 0;  // nanoseconds with no batch to render
  auto idleSince = Clock::now();
  BatchRenderer renderer(camera, integrator, job, film);
  for (int open = kAsked; open > 0;) {
    MPI_Status status;
    if (!poller.poll(status)) continue;
    const uint64_t received = threadCpuNanoseconds();
    waiting += since(idleSince);
    const std::vector<uint32_t> message = receive(status);
    --open;
    if (status.MPI_TAG == kDone) continue;
    Reader in{message};
    const uint32_t end = in.u32();
    renderer.start(unpackTiles(in, job, film), end);
    messaging += threadCpuNanoseconds() - received;
    // The last result's send, kept going while this batch renders; once the batch is done, in
    // sleeps rather than a spin on MPI_Test (rank 0 may share this core).
    for (int sent = 0, pause = 50; !sent;) {
      MPI_Test(&sending, &sent, MPI_STATUS_IGNORE);
      if (sent) break;
      if (renderer.waitFor(std::chrono::milliseconds(1))) {
        std::this_thread::sleep_for(std::chrono::microseconds(pause));
        pause = std::min(2 * pause, 2000);
      }
    }
    renderer.wait();
    const uint64_t rendering = renderer.renderNanoseconds();
    const uint64_t packing = threadCpuNanoseconds();
    result = Writer{};
    result.u32(threads);
    result.u32(job.cancel && *job.cancel ? uint32_t(std::max(1, signal())) : 0);
    packCounts(result, renderer.counts());
    result.u64(renderer.added());
    result.u64(messaging);
    result.u64(waiting);
    result.u64(rendering);
    waiting = 0;
    packTiles(result, job, film, renderer.tiles());
    MPI_Isend(result.words.data(), int(result.words.size()), MPI_UINT32_T, 0, kResult,
              MPI_COMM_WORLD, &sending);
    messaging = threadCpuNanoseconds() - packing;  // reported with the next result
    idleSince = Clock::now();
    ++open;
  }
  MPI_Wait(&sending, MPI_STATUS_IGNORE);
}

}  // namespace kousen
