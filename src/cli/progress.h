// A one-line progress report on stderr ("label 120/700  85.3/s  ETA 6.8 s"), shown only on an
// interactive terminal and never with --json.
#pragma once

#include <chrono>
#include <string>

namespace concord::cli {

class Progress {
 public:
  Progress(std::string label, std::size_t total, bool enabled);
  void update(std::size_t done);
  // For work whose size becomes known only once it starts (loading a sequence).
  void update(std::size_t done, std::size_t total) {
    total_ = total;
    update(done);
  }
  void finish();

 private:
  std::string label_;
  std::size_t total_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_, last_;
};

// True when stderr is a terminal.
bool stderr_is_terminal();

}  // namespace concord::cli
