// Cost of one PCM loop-invariant pair test on the real graphs (sphere2500 3D, w20000 2D), the
// inner loop of pose-graph PCM: L closures cost L^2/2 of these. Run from the repository root:
//   ./build/bin/bench_loop_invariant
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <iostream>
#include <map>
#include <string>

#include "concord/io/g2o.h"
#include "concord/pose_graph/loop_invariant.h"
#include "concord/pose_graph/pose_graph.h"

namespace {

const concord::pose_graph::LoopClosureInvariant& invariant_of(const std::string& path) {
  static std::map<std::string, concord::pose_graph::LoopClosureInvariant> cache;
  if (auto it = cache.find(path); it != cache.end()) return it->second;
  concord::io::PoseGraphReadOptions options;
  options.information_is_sqrt = true;
  auto data = concord::io::read_pose_graph(path, options);
  if (!data.ok()) {
    std::cerr << data.status().message() << "\n";
    std::exit(1);
  }
  auto graph = concord::pose_graph::make_pose_graph(*data);
  if (!graph.ok()) std::exit(1);
  auto inv = concord::pose_graph::LoopClosureInvariant::create(
      *graph, concord::pose_graph::chi2_999(graph->residual_dof()));
  if (!inv.ok()) std::exit(1);
  return cache.emplace(path, std::move(*inv)).first->second;
}

void run(benchmark::State& state, const std::string& path) {
  const auto& inv = invariant_of(path);
  const std::size_t n = inv.size();
  std::size_t a = 0, b = n / 2;
  double sum = 0.0;
  for (auto _ : state) {
    sum += inv.score(a, b);
    a = (a + 7) % n;
    b = (b + 13) % n;
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(state.iterations());
}

void BM_LoopScoreSphere2500(benchmark::State& state) {
  run(state, "../shared/data/pose_graphs/sphere2500.txt");
}
void BM_LoopScoreW20000(benchmark::State& state) {
  run(state, "../shared/data/pose_graphs/w20000.txt");
}
BENCHMARK(BM_LoopScoreSphere2500);
BENCHMARK(BM_LoopScoreW20000);

}  // namespace

BENCHMARK_MAIN();
