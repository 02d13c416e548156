// KdTree: a static 3D k-d tree for nearest-neighbour association and k-NN covariance
// estimation in registration. Built once over a point set (median splits on the widest axis,
// leaves of up to 8 points), queried many times; the results are deterministic (ties broken by
// the smaller index) and equal a brute-force search.
#pragma once

#include <Eigen/Core>
#include <cstdint>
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

  std::size_t size() const { return points_.size(); }
  // The k nearest points to `query`, closest first (fewer when the tree has fewer points).
  std::vector<Neighbor> knn(const Eigen::Vector3d& query, std::size_t k) const;
  // The nearest point at distance <= max_distance, or index UINT32_MAX when there is none.
  Neighbor nearest(const Eigen::Vector3d& query,
                   double max_distance = std::numeric_limits<double>::infinity()) const;

 private:
  struct Node {
    std::uint32_t begin, end;  // range of order_ for leaves
    std::int32_t left = -1, right = -1;
    int axis = -1;             // -1 for a leaf
    double split = 0.0;
  };
  std::int32_t build(std::uint32_t begin, std::uint32_t end);
  template <class Visitor>
  void search(std::int32_t node, const Eigen::Vector3d& q, Visitor& visit, double& bound) const;

  std::vector<Eigen::Vector3d> points_;
  std::vector<std::uint32_t> order_;
  std::vector<Node> nodes_;
};

}  // namespace concord::geometry
