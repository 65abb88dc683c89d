#include "kousen/distributed/tile_dealer.h"

#include <mpi.h>

#include <chrono>
#include <cstring>
#include <future>
#include <stdexcept>
#include <thread>

namespace kousen {

namespace {

// Messages, each a vector of 32-bit words:
//   request  rank → 0: threads
//   result   rank → 0: threads, signal, ray counts, samples added, nanoseconds spent on the
//            last batch's messages, tiles — and a request
//   batch    0 → rank: end, tiles
//   done     0 → rank: nothing
// where tiles = count, then per tile its index and per pixel r, g, b and the sample count.
enum Tag : int { kRequest = 1, kResult, kBatch, kDone };

// Requests a rank keeps open: its next batch is on its way while it renders this one.
constexpr int kAsked = 2;

// After a stop, how long rank 0 waits for the tiles out at other ranks before it gives them up
// (a rank that died never answers): a rank that stops answers within a sample, and mpirun
// follows the SIGTERM it sends on a rank's death by a SIGKILL within about a second.
constexpr double kGraceSeconds = 0.25;

struct Writer {
  std::vector<uint32_t> words;
  void u32(uint32_t v) { words.push_back(v); }
  void u64(uint64_t v) { words.insert(words.end(), {uint32_t(v), uint32_t(v >> 32)}); }
  void f32(float v) {
    uint32_t w;
    std::memcpy(&w, &v, 4);
    words.push_back(w);
  }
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
  float f32() {
    const uint32_t w = u32();
    float v;
    std::memcpy(&v, &w, 4);
    return v;
  }
};

void packTiles(Writer& out, const RenderJob& job, const Film& film, std::span<const int> tiles) {
  out.u32(uint32_t(tiles.size()));
  for (int tile : tiles) {
    out.u32(uint32_t(tile));
    const PixelRect r = tileRect(job, tile);
    for (int y = r.y0; y < r.y1; ++y)
      for (int x = r.x0; x < r.x1; ++x) {
        const size_t i = size_t(y) * size_t(job.width) + size_t(x);
        out.f32(film.sum[i].r), out.f32(film.sum[i].g), out.f32(film.sum[i].b);
        out.u32(film.samples[i]);
      }
  }
}

std::vector<int> unpackTiles(Reader& in, const RenderJob& job, Film& film) {
  std::vector<int> tiles(in.u32());
  const int count = TileSet::tilesX(job.width) * TileSet::tilesY(job.height);
  for (int& tile : tiles) {
    tile = int(in.u32());
    if (tile < 0 || tile >= count) throw std::runtime_error("MPI: a message names no tile");
    const PixelRect r = tileRect(job, tile);
    for (int y = r.y0; y < r.y1; ++y)
      for (int x = r.x0; x < r.x1; ++x) {
        const size_t i = size_t(y) * size_t(job.width) + size_t(x);
        film.sum[i].r = in.f32(), film.sum[i].g = in.f32(), film.sum[i].b = in.f32();
        film.samples[i] = in.u32();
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
  static constexpr std::chrono::microseconds kShortest{50}, kLongest{2000};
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
      tiles_(tilesOf(job)) {}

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
  const size_t count = std::max<size_t>(
      1, std::min<size_t>(2 * size_t(threads), left / (2 * size_t(world_.size()))));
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

RayCounts TileDealer::pass(uint32_t end) {
  {
    std::lock_guard lock(queueMutex_);
    queue_.assign(tiles_.rbegin(), tiles_.rend());  // dealt in row-major order
  }
  // Rank 0's own workers take from the same queue.
  RayCounts total, local;
  std::atomic<bool> localDone{false};
  std::thread own([&] {
    const size_t count = 2 * size_t(std::max(1, job_.threads));
    for (std::vector<int> batch; !(batch = take(count)).empty();)
      local += renderTiles(camera_, integrator_, job_, film_, batch, end, progress_);
    localDone = true;
  });
  std::vector<Waiting> waiting;
  std::swap(waiting, waiting_);
  for (const Waiting& w : waiting) deal(w.rank, end, w.threads);

  using Clock = std::chrono::steady_clock;
  Clock::time_point stoppedAt{};
  Poller poller(MPI_ANY_SOURCE);
  while (!localDone || inFlight_ > 0) {
    if (interrupt_ && !stop_) stop_ = true;
    if (stop_ && stoppedAt == Clock::time_point{}) stoppedAt = Clock::now();
    if (stop_ && inFlight_ > 0 &&
        std::chrono::duration<double>(Clock::now() - stoppedAt).count() > kGraceSeconds) {
      lost_ = true;  // the tiles out there stay as they were before this pass
      break;
    }
    completeSends(false);
    MPI_Status status;
    if (!poller.poll(status)) continue;
    const auto handling = Clock::now();
    const std::vector<uint32_t> message = receive(status);
    Reader in{message};
    const int threads = int(in.u32());
    ++overhead_.messages;
    if (status.MPI_TAG == kResult) {
      const int signal = int(in.u32());
      total += unpackCounts(in);
      const uint64_t added = in.u64();
      overhead_.othersSeconds += double(in.u64()) * 1e-9;
      inFlight_ -= unpackTiles(in, job_, film_).size();
      if (progress_) progress_->samplesDone += added;
      if (signal && !stop_) {
        interruptedRank_ = status.MPI_SOURCE, interruptSignal_ = signal;
        stop_ = true;
      }
    }
    deal(status.MPI_SOURCE, end, threads);  // a result asks for the next batch
    overhead_.rank0Seconds += std::chrono::duration<double>(Clock::now() - handling).count();
  }
  own.join();
  total += local;
  return total;
}

bool TileDealer::finish() {
  if (lost_) return false;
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

void serveTiles(const Camera& camera, const Integrator& integrator, const RenderJob& job,
                const std::function<int()>& signal) {
  Film film(job.width, job.height);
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
  uint64_t messaging = 0;  // nanoseconds: receiving and unpacking a batch, packing its result
  auto since = [](Clock::time_point t) {
    return uint64_t(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t).count());
  };
  for (int open = kAsked; open > 0;) {
    MPI_Status status;
    if (!poller.poll(status)) continue;
    const auto received = Clock::now();
    const std::vector<uint32_t> message = receive(status);
    --open;
    if (status.MPI_TAG == kDone) continue;
    Reader in{message};
    const uint32_t end = in.u32();
    const std::vector<int> tiles = unpackTiles(in, job, film);
    messaging += since(received);
    RenderProgress done;
    auto rendering = std::async(std::launch::async, [&] {
      return renderTiles(camera, integrator, job, film, tiles, end, &done);
    });
    for (int sent = 0; !sent;) {
      MPI_Test(&sending, &sent, MPI_STATUS_IGNORE);
      if (!sent) rendering.wait_for(std::chrono::milliseconds(1));
    }
    const RayCounts counts = rendering.get();
    const auto packing = Clock::now();
    result = Writer{};
    result.u32(threads);
    result.u32(job.cancel && *job.cancel ? uint32_t(std::max(1, signal())) : 0);
    packCounts(result, counts);
    result.u64(done.samplesDone);
    result.u64(messaging);
    packTiles(result, job, film, tiles);
    MPI_Isend(result.words.data(), int(result.words.size()), MPI_UINT32_T, 0, kResult,
              MPI_COMM_WORLD, &sending);
    messaging = since(packing);  // reported with the next result
    ++open;
  }
  MPI_Wait(&sending, MPI_STATUS_IGNORE);
}

}  // namespace kousen
