#include "interrupts.h"

#include <signal.h>
#include <unistd.h>

namespace kousen {

namespace {

std::atomic<bool> gRequested{false};
std::atomic<int> gSignal{0};
struct sigaction gPreviousInt, gPreviousTerm;

void onSignal(int sig) {
  if (gRequested.exchange(true)) _exit(128 + sig);  // the second one: no more waiting
  gSignal = sig;
  static const char message[] =
      "\nkousen: interrupted: finishing the tiles under way and saving the image so far "
      "(interrupt again to quit at once)\n";
  [[maybe_unused]] const ssize_t n = write(STDERR_FILENO, message, sizeof message - 1);
}

}  // namespace

InterruptGuard::InterruptGuard() {
  static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);
  gRequested = false;
  gSignal = 0;
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &gPreviousInt);
  sigaction(SIGTERM, &sa, &gPreviousTerm);
}

InterruptGuard::~InterruptGuard() {
  sigaction(SIGINT, &gPreviousInt, nullptr);
  sigaction(SIGTERM, &gPreviousTerm, nullptr);
}

const std::atomic<bool>& InterruptGuard::requested() const { return gRequested; }
int InterruptGuard::signal() const { return gSignal; }

}  // namespace kousen
