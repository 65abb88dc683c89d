#include "progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <string>

namespace kousen {

namespace {

std::string clock(double seconds) {
  const long s = long(seconds + 0.5);
  return s >= 3600 ? fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
                   : fmt::format("{:02}:{:02}", s / 60, s % 60);
}

}  // namespace

ProgressReporter::ProgressReporter(const RenderProgress& progress, uint64_t totalSamples,
                                   bool enabled, double timeBudget)
    : progress_(progress),
      total_(totalSamples),
      timeBudget_(timeBudget),
      terminal_(::isatty(STDERR_FILENO)),
      start_(std::chrono::steady_clock::now()) {
  if (enabled) thread_ = std::thread([this] { run(); });
}

ProgressReporter::~ProgressReporter() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
  print(true);
}

void ProgressReporter::run() {
  const auto period = terminal_ ? std::chrono::milliseconds(200) : std::chrono::seconds(5);
  std::unique_lock lock(mutex_);
  while (!wake_.wait_for(lock, period, [this] { return stop_; })) print(false);
}

void ProgressReporter::print(bool final) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  double fraction = total_ ? double(progress_.samplesDone.load()) / double(total_) : 1.0;
  if (timeBudget_ > 0) fraction = std::min(1.0, std::max(fraction, elapsed / timeBudget_));
  const std::string eta = fraction > 0 ? clock(elapsed * (1 - fraction) / fraction) : "--:--";
  if (terminal_) {
    constexpr int kWidth = 30;
    const int filled = int(fraction * kWidth);
    std::fprintf(stderr, "\r[%s%s] %5.1f%%  elapsed %s  ETA %s%s", std::string(filled, '#').c_str(),
                 std::string(kWidth - filled, ' ').c_str(), 100 * fraction, clock(elapsed).c_str(),
                 eta.c_str(), final ? "\n" : "");
  } else if (!final) {
    std::fprintf(stderr, "kousen: %.1f%% done, elapsed %s, ETA %s\n", 100 * fraction,
                 clock(elapsed).c_str(), eta.c_str());
  }
  std::fflush(stderr);
}

}  // namespace kousen
