#include <iostream>

#include "concord/core/consistency_graph.h"
#include "concord/core/euclidean_invariant.h"
#include "concord/registration/synthetic.h"
#include "concord/solvers/clique_solvers.h"

int main() {
  // 500 putative 3D matches, 90% of them wrong (seeded, with known ground truth).
  concord::registration::SyntheticCorrespondenceParams params;
  params.num_correspondences = 500;
  params.outlier_ratio = 0.9;
  params.noise_sigma_m = 0.005;
  auto data = concord::registration::make_synthetic_correspondences(params);
  if (!data.ok()) return std::cerr << data.status().to_string() << "\n", 1;

  // Two matches agree when the rigid motion preserved their distance (within 3 cm).
  auto invariant = concord::EuclideanInvariant::create(data->set, {.epsilon_m = 0.03});
  if (!invariant.ok()) return std::cerr << invariant.status().to_string() << "\n", 1;
  auto graph = concord::build_consistency_graph(*invariant);

  // The largest mutually consistent subset is a maximum clique; "exact" proves it optimal.
  const concord::CliqueResult clique = concord::solvers::solve_max_clique(*graph, "exact");

  std::size_t correct = 0;
  for (const std::size_t i : clique.vertices) correct += data->is_inlier[i];
  std::cout << "kept " << clique.vertices.size() << " of " << data->set.size()
            << (clique.proven_optimal ? " (proven maximum)" : "") << ", precision "
            << double(correct) / clique.vertices.size() << ", recall "
            << double(correct) / data->num_inliers() << "\n";
}
