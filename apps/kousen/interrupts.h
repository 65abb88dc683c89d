#pragma once

#include <atomic>

namespace kousen {

// While alive, SIGINT and SIGTERM set `requested` (a render then stops within a tile and saves
// what it has); a second one ends the process at once. The previous handlers come back after.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  const std::atomic<bool>& requested() const;
  int signal() const;  // the signal that asked to stop, or 0
};

}  // namespace kousen
