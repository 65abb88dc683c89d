#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

#include "kousen/render/renderer.h"

namespace kousen {

// Reports a render's progress on stderr from a thread of its own: a redrawn bar with
// percentage, elapsed time and ETA on a terminal, a plain line every few seconds otherwise.
// With a time budget (--time), whichever of samples and time runs out first sets the progress.
class ProgressReporter {
 public:
  ProgressReporter(const RenderProgress& progress, uint64_t totalSamples, bool enabled,
                   double timeBudget = 0);
  ~ProgressReporter();  // stops the thread and finishes the bar's line
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

 private:
  void run();
  void print(bool final);

  const RenderProgress& progress_;
  uint64_t total_;
  double timeBudget_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace kousen
