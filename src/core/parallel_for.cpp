#include "concord/core/parallel_for.h"

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace concord {

std::size_t parallel_workers(std::size_t count, int threads) {
  return std::max<std::size_t>(
      1, std::min<std::size_t>(static_cast<std::size_t>(std::max(1, threads)), count));
}

void parallel_for(std::size_t count, int threads,
                  const std::function<void(std::size_t index, std::size_t worker)>& task) {
  std::atomic<std::size_t> next{0};
  auto work = [&](std::size_t worker) {
    for (std::size_t i = next++; i < count; i = next++) task(i, worker);
  };
  const std::size_t workers = parallel_workers(count, threads);
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(work, w);
  work(0);
  for (std::thread& t : pool) t.join();
}

}  // namespace concord
