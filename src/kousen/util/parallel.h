#pragma once

#include <cstddef>
#include <functional>

namespace kousen {

// Runs body(begin, end) over [0, n) in chunks of `grain`, handed out dynamically to `threads`
// workers (0: those of the enclosing withWorkers, or one per hardware thread outside one; in
// ThreadSanitizer builds always one per hardware thread).
// oneTBB does the scheduling; in ThreadSanitizer builds plain std::threads do (Debian's libtbb
// is not instrumented, so TSan would report TBB's own synchronisation as races and hide ours).
void parallelFor(size_t n, size_t grain, int threads,
                 const std::function<void(size_t begin, size_t end)>& body);

// Runs a and b, concurrently when a worker is free (oneTBB's parallel_invoke; a second
// std::thread in ThreadSanitizer builds). For recursive divide and conquer.
void parallelInvoke(const std::function<void()>& a, const std::function<void()>& b);

// Runs f with at most `threads` workers (0: all) for the parallel calls inside it.
void withWorkers(int threads, const std::function<void()>& f);

// The number of workers `threads` asks for (0: one per hardware thread).
int workerCount(int threads);

}  // namespace kousen
