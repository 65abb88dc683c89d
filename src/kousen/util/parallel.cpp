#include "kousen/util/parallel.h"

#include <algorithm>
#include <thread>

#ifdef KOUSEN_PARALLEL_STD_THREADS
#include <atomic>
#include <vector>
#else
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>
#endif

namespace kousen {

int workerCount(int threads) {
  return threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
}

void parallelFor(size_t n, size_t grain, int threads,
                 const std::function<void(size_t, size_t)>& body) {
  grain = std::max<size_t>(grain, 1);
#ifdef KOUSEN_PARALLEL_STD_THREADS
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t begin; (begin = next.fetch_add(grain)) < n;)
      body(begin, std::min(n, begin + grain));
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < workerCount(threads); ++i) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
#else
  auto run = [&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, grain),
                      [&](const tbb::blocked_range<size_t>& r) { body(r.begin(), r.end()); });
  };
  // 0 means the workers of the arena we are in (all of them, unless inside withWorkers): an
  // arena of its own would ignore withWorkers' limit, and creating one and moving workers into
  // it costs more than a small loop.
  if (threads <= 0)
    run();
  else
    tbb::task_arena(threads).execute(run);
#endif
}

void parallelInvoke(const std::function<void()>& a, const std::function<void()>& b) {
#ifdef KOUSEN_PARALLEL_STD_THREADS
  std::thread second(b);
  a();
  second.join();
#else
  tbb::parallel_invoke(a, b);
#endif
}

void withWorkers(int threads, const std::function<void()>& f) {
#ifdef KOUSEN_PARALLEL_STD_THREADS
  (void)threads;
  f();
#else
  tbb::task_arena(workerCount(threads)).execute(f);
#endif
}

}  // namespace kousen
