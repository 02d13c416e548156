#include "concord/core/params.h"

#include <cmath>
#include <thread>

namespace concord {

int resolve_thread_count(int requested) {
  if (requested > 0) return requested;
  const unsigned hardware = std::thread::hardware_concurrency();
  return hardware == 0 ? 1 : static_cast<int>(hardware);
}

Status validate_thread_count(int threads, const std::string& field) {
  if (threads < 0) {
    return invalid_argument(field + " must be >= 0 (0 = all cores), got " +
                            std::to_string(threads));
  }
  return ok_status();
}

Status validate_positive(double value, const std::string& field) {
  if (!std::isfinite(value) || value <= 0.0) {
    return invalid_argument(field + " must be finite and > 0, got " + std::to_string(value));
  }
  return ok_status();
}

}  // namespace concord
