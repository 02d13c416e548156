// KdTree: a static 3D k-d tree for nearest-neighbour association and k-NN covariance
// estimation in registration. Built once over a point set (median splits on the widest axis,
// leaves of up to 12 points stored contiguously), queried many times; a subtree is skipped when
// the distance from the query to its cell (all axes, as in Arya and Mount's incremental
// distance) exceeds the current bound. The results are deterministic (ties broken by the
// smaller index) and equal a brute-force search.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

namespace concord::geometry {

struct Neighbor {
  std::uint32_t index;
  double squared_distance;
};

class KdTree {
 public:
  KdTree() = default;
  explicit KdTree(const std::vector<Eigen::Vector3d>& points);

  std::size_t size() const { return leaf_points_.size(); }
  // The input indices in leaf order: consecutive ones are near each other in space.
  const std::vector<std::uint32_t>& leaf_order() const { return leaf_index_; }
  // The k nearest points to `query`, closest first (fewer when the tree has fewer points).
  std::vector<Neighbor> knn(const Eigen::Vector3d& query, std::size_t k) const;
  // The same into `out` (cleared first), so a loop of queries reuses one buffer.
  void knn(const Eigen::Vector3d& query, std::size_t k, std::vector<Neighbor>& out) const;
  // The k nearest neighbours of each of the tree's own points (itself among them), as knn()
  // gives them: visit(i, row) once per input index i, in the tree's leaf order, `row` valid
  // during the call only. Faster than a loop of knn() queries (see the definition).
  void for_each_member_knn(
      std::size_t k,
      const std::function<void(std::uint32_t, const std::vector<Neighbor>&)>& visit) const;
  // The nearest point at distance <= max_distance, or index UINT32_MAX when there is none.
  // `hint`, a point index likely near the answer (the previous ICP iteration's match), only
  // tightens the search's bound from the start: the result is the same with or without it.
  Neighbor nearest(const Eigen::Vector3d& query,
                   double max_distance = std::numeric_limits<double>::infinity(),
                   std::uint32_t hint = UINT32_MAX) const;

 private:
  struct Node {
    std::uint32_t begin, end;  // range of leaf_points_ for leaves
    std::int32_t left = -1, right = -1;
    int axis = -1;  // -1 for a leaf
    double split = 0.0;
  };
  std::int32_t build(const std::vector<Eigen::Vector3d>& points, std::vector<std::uint32_t>& order,
                     std::uint32_t begin, std::uint32_t end);
  // Calls visit(leaf_position, squared_distance, bound) for every point within squared distance
  // `bound` of the query that the search reaches, nearer cells first; visit may shrink the
  // bound.
  template <class Visit>
  void search(const Eigen::Vector3d& query, double bound, Visit&& visit) const;
  // The recursion of search(): `offset` holds, per axis, the query's distance to the cell of
  // `node` along that axis (Arya and Mount's incremental distance).
  template <class Visit>
  void descend(std::int32_t node, const Eigen::Vector3d& query, Visit& visit, double& bound,
               double offset[3]) const;
  // knn() when every one of the k nearest is known to lie within squared distance `bound`
  // (any upper bound on the k-th distance gives the same row as infinity, sooner).
  void knn_within(const Eigen::Vector3d& query, std::size_t k, double bound,
                  std::vector<Neighbor>& out) const;

  std::vector<Eigen::Vector3d> leaf_points_;      // the points in leaf order
  std::vector<double> leaf_x_, leaf_y_, leaf_z_;  // the same as coordinate arrays
  std::vector<std::uint32_t> leaf_index_;         // their indices in the input
  std::vector<std::uint32_t> leaf_position_;      // inverse of leaf_index_
  std::vector<Node> nodes_;
};

}  // namespace concord::geometry
