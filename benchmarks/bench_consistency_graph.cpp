// Consistency-graph build time: N correspondences, all N(N-1)/2 pair tests, one core and all
// cores, and the update from the previous ICP iteration's graph. Target (issue #2): N = 2000
// Euclidean in <= 5 ms on one core.
//   build/bin/bench_consistency_graph --benchmark_min_time=0.5
#include <benchmark/benchmark.h>

#include <cmath>

#include "concord/core/consistency_graph.h"
#include "concord/core/euclidean_invariant.h"
#include "concord/core/mahalanobis_invariant.h"
#include "concord/registration/synthetic.h"

namespace {

concord::CorrespondenceSet make_set(std::size_t n) {
  concord::registration::SyntheticCorrespondenceParams params;
  params.num_correspondences = n;
  params.outlier_ratio = 0.9;
  params.noise_sigma_m = 0.005;
  params.seed = 1;
  return concord::registration::make_synthetic_correspondences(params)->set;
}

// Graph build time for an invariant made by make(set).
template <class MakeInvariant>
void run_graph_benchmark(benchmark::State& state, MakeInvariant make) {
  const concord::CorrespondenceSet set = make_set(static_cast<std::size_t>(state.range(0)));
  const auto invariant = make(set);
  const int threads = static_cast<int>(state.range(1));
  for (auto _ : state) {
    auto graph = concord::build_consistency_graph(*invariant, {threads});
    benchmark::DoNotOptimize(graph);
  }
  state.counters["pairs/s"] = benchmark::Counter(0.5 * state.range(0) * (state.range(0) - 1),
                                                 benchmark::Counter::kIsIterationInvariantRate);
}

void BM_EuclideanGraph(benchmark::State& state) {
  run_graph_benchmark(state, [](const concord::CorrespondenceSet& set) {
    return concord::EuclideanInvariant::create(set, {0.03});
  });
}

void BM_MahalanobisGraph(benchmark::State& state) {
  run_graph_benchmark(state, [](const concord::CorrespondenceSet& set) {
    return concord::MahalanobisInvariant::create(set, {6.63});
  });
}

// The graph of the next ICP iteration: 3% of the matches replaced by new ones (spread over the
// set, as the association changes a few matches per iteration), the rest copied from the
// previous graph. Against BM_MahalanobisGraph's fresh build of the same N.
void BM_MahalanobisGraphUpdate(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  const concord::CorrespondenceSet before = make_set(n);
  concord::registration::SyntheticCorrespondenceParams params;
  params.num_correspondences = n;
  params.outlier_ratio = 0.9;
  params.noise_sigma_m = 0.005;
  params.seed = 2;
  const concord::CorrespondenceSet others =
      concord::registration::make_synthetic_correspondences(params)->set;
  concord::CorrespondenceSet after;
  std::vector<std::size_t> previous_vertex;
  for (std::size_t i = 0; i < n; ++i) {
    const bool replaced = i % 33 == 16;
    const concord::CorrespondenceSet& from = replaced ? others : before;
    after.add(from.source[i], from.target[i], from.source_covariance[i], from.target_covariance[i]);
    previous_vertex.push_back(replaced ? concord::kNewVertex : i);
  }
  const auto earlier = concord::MahalanobisInvariant::create(before, {6.63});
  const auto now = concord::MahalanobisInvariant::create(after, {6.63});
  const auto previous = concord::build_consistency_graph(*earlier, {1});
  for (auto _ : state) {
    auto graph = concord::update_consistency_graph(*now, *previous, previous_vertex, {1});
    benchmark::DoNotOptimize(graph);
  }
}

// Same-process reference: the textbook double-precision loop over pairs with Eigen norms and one
// add_edge per consistent pair (what a straightforward PCM implementation does).
void BM_NaiveEuclideanGraph(benchmark::State& state) {
  const concord::CorrespondenceSet set = make_set(static_cast<std::size_t>(state.range(0)));
  const std::size_t n = set.size();
  for (auto _ : state) {
    concord::ConsistencyGraph graph(n);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        const double dp = (set.source[i] - set.source[j]).norm();
        const double dq = (set.target[i] - set.target[j]).norm();
        if (std::abs(dp - dq) <= 0.03) graph.add_edge(i, j);
      }
    }
    benchmark::DoNotOptimize(graph);
  }
}

}  // namespace

BENCHMARK(BM_EuclideanGraph)
    ->ArgsProduct({{500, 1000, 2000, 5000}, {1, 0}})
    ->ArgNames({"N", "threads"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NaiveEuclideanGraph)
    ->Arg(500)
    ->Arg(1000)
    ->Arg(2000)
    ->Arg(5000)
    ->ArgName("N")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MahalanobisGraph)
    ->ArgsProduct({{200, 500, 1000, 2000, 5000}, {1, 0}})
    ->ArgNames({"N", "threads"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MahalanobisGraphUpdate)
    ->Arg(200)
    ->Arg(500)
    ->Arg(2000)
    ->ArgName("N")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
