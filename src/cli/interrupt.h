// Ctrl-C for long runs: while an InterruptGuard lives, SIGINT sets a flag that runners poll, so
// they stop between scans and write complete files or none. A second Ctrl-C exits at once.
#pragma once

#include <atomic>

namespace concord::cli {

class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  const std::atomic<bool>& flag() const;
  bool interrupted() const { return flag().load(); }
};

}  // namespace concord::cli
