// Clique solvers on synthetic registration consistency graphs (N correspondences in a 1 m cube,
// outlier ratio, Euclidean invariant epsilon = 3 cm; the setting of shared/data/dimacs/PEERS.md).
// Issue #3 target: greedy >= 90% of omega in < 1 ms at N = 1000.
//   build/bin/bench_clique --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include "concord/core/euclidean_invariant.h"
#include "concord/registration/synthetic.h"
#include "concord/solvers/clique_solvers.h"

namespace {

concord::ConsistencyGraph make_graph(std::size_t n, double outlier_ratio) {
  concord::registration::SyntheticCorrespondenceParams params;
  params.num_correspondences = n;
  params.outlier_ratio = outlier_ratio;
  params.noise_sigma_m = 0.005;
  params.seed = 1;
  const auto data = concord::registration::make_synthetic_correspondences(params);
  const auto invariant = concord::EuclideanInvariant::create(data->set, {0.03});
  return *concord::build_consistency_graph(*invariant, {1});
}

void run_solver(benchmark::State& state, const char* solver) {
  const double outliers = static_cast<double>(state.range(1)) / 100.0;
  const concord::ConsistencyGraph graph = make_graph(static_cast<std::size_t>(state.range(0)), outliers);
  const concord::CliqueResult exact = concord::solvers::solve_max_clique(graph, "exact");
  std::size_t found = 0;
  for (auto _ : state) {
    const concord::CliqueResult r = concord::solvers::solve_max_clique(graph, solver);
    found = r.vertices.size();
    benchmark::DoNotOptimize(found);
  }
  state.counters["omega"] = static_cast<double>(exact.vertices.size());
  state.counters["found"] = static_cast<double>(found);
  state.counters["ratio"] = static_cast<double>(found) / static_cast<double>(exact.vertices.size());
}

void BM_Exact(benchmark::State& state) { run_solver(state, "exact"); }
void BM_Greedy(benchmark::State& state) { run_solver(state, "greedy"); }
void BM_KCore(benchmark::State& state) { run_solver(state, "kcore"); }

}  // namespace

#define CONCORD_CLIQUE_ARGS \
  ArgsProduct({{500, 1000, 2000, 5000}, {50, 90, 99}})->ArgNames({"N", "outlier%"})
BENCHMARK(BM_Exact)->CONCORD_CLIQUE_ARGS->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Greedy)->CONCORD_CLIQUE_ARGS->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KCore)->CONCORD_CLIQUE_ARGS->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
