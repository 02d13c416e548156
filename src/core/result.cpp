#include "concord/core/result.h"

namespace concord {

std::string_view to_string(StatusCode code) {
  switch (code) {
    case StatusCode::kOk: return "ok";
    case StatusCode::kInvalidArgument: return "invalid_argument";
    case StatusCode::kInvalidInput: return "invalid_input";
    case StatusCode::kIoError: return "io_error";
    case StatusCode::kTooFewCorrespondences: return "too_few_correspondences";
    case StatusCode::kDegenerate: return "degenerate";
    case StatusCode::kTimeLimit: return "time_limit";
    case StatusCode::kNotConverged: return "not_converged";
    case StatusCode::kDiverged: return "diverged";
    case StatusCode::kCancelled: return "cancelled";
    case StatusCode::kInternal: return "internal";
  }
  return "unknown";
}

std::string Status::to_string() const {
  std::string text(concord::to_string(code_));
  if (!message_.empty()) text += ": " + message_;
  return text;
}

}  // namespace concord
