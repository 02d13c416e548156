#include "interrupt.h"

#include <unistd.h>

#include <csignal>
#include <cstdlib>

namespace concord::cli {
namespace {

std::atomic<bool> g_interrupted{false};
void (*g_previous)(int) = SIG_DFL;

extern "C" void on_sigint(int) {
  if (g_interrupted.exchange(true)) std::_Exit(130);
  constexpr char kMessage[] = "\ninterrupted: finishing the current scan, then stopping\n";
  [[maybe_unused]] const ssize_t n = write(2, kMessage, sizeof(kMessage) - 1);
}

}  // namespace

InterruptGuard::InterruptGuard() {
  g_interrupted = false;
  g_previous = std::signal(SIGINT, on_sigint);
}

InterruptGuard::~InterruptGuard() { std::signal(SIGINT, g_previous); }

const std::atomic<bool>& InterruptGuard::flag() const { return g_interrupted; }

}  // namespace concord::cli
