// parallel_for: the one way concord runs independent tasks on several threads.
#pragma once

#include <cstddef>
#include <functional>

namespace concord {

// How many workers parallel_for(count, threads, ...) uses: min(threads, count), at least 1
// (`threads` as resolved by resolve_thread_count). Size per-worker scratch with it.
std::size_t parallel_workers(std::size_t count, int threads);

// Calls task(index, worker) for every index < count on parallel_workers(count, threads)
// threads, the caller's being worker 0; indices are handed out in order as workers free up.
// Each task must depend only on its index (per-worker scratch left as found) and write only its
// own result slot, so results never depend on the thread count.
void parallel_for(std::size_t count, int threads,
                  const std::function<void(std::size_t index, std::size_t worker)>& task);

}  // namespace concord
