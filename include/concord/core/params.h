// Conventions shared by every parameter struct in concord.
//
// Each solver, invariant and problem has a Params/Options struct with documented defaults and a
// `Status validate() const` that names the offending field. Thread counts follow one rule:
// `threads = 0` means "all hardware threads", a positive number is used as given, and results
// never depend on it (work is partitioned by fixed rules, reductions are order-independent).
#pragma once

#include <string>

#include "concord/core/result.h"

namespace concord {

// The number of worker threads to use for a requested count (0 = all hardware threads, >= 1).
int resolve_thread_count(int requested);

// Common check for a `threads` field: must be >= 0. `field` names it in the message.
Status validate_thread_count(int threads, const std::string& field);

// Common check for a positive, finite parameter.
Status validate_positive(double value, const std::string& field);

}  // namespace concord
