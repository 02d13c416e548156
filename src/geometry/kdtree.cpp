#include "concord/geometry/kdtree.h"

#include <algorithm>

namespace concord::geometry {
namespace {

constexpr std::uint32_t kLeafSize = 8;

// Orders neighbours by distance, then index: the deterministic tie-break.
bool closer(const Neighbor& a, const Neighbor& b) {
  return a.squared_distance < b.squared_distance ||
         (a.squared_distance == b.squared_distance && a.index < b.index);
}

}  // namespace

KdTree::KdTree(const std::vector<Eigen::Vector3d>& points) : points_(points) {
  order_.resize(points_.size());
  for (std::uint32_t i = 0; i < order_.size(); ++i) order_[i] = i;
  nodes_.reserve(2 * points_.size() / kLeafSize + 2);
  if (!points_.empty()) build(0, static_cast<std::uint32_t>(points_.size()));
}

std::int32_t KdTree::build(std::uint32_t begin, std::uint32_t end) {
  const auto id = static_cast<std::int32_t>(nodes_.size());
  nodes_.push_back({begin, end});
  if (end - begin <= kLeafSize) return id;
  Eigen::Vector3d lo = points_[order_[begin]], hi = lo;
  for (std::uint32_t i = begin; i < end; ++i) {
    lo = lo.cwiseMin(points_[order_[i]]);
    hi = hi.cwiseMax(points_[order_[i]]);
  }
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  if (hi[axis] == lo[axis]) return id;  // all points equal: keep as one leaf
  const std::uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](std::uint32_t a, std::uint32_t b) {
                     return points_[a][axis] < points_[b][axis] ||
                            (points_[a][axis] == points_[b][axis] && a < b);
                   });
  const double split = points_[order_[mid]][axis];
  const std::int32_t left = build(begin, mid);
  const std::int32_t right = build(mid, end);
  nodes_[static_cast<std::size_t>(id)].axis = axis;
  nodes_[static_cast<std::size_t>(id)].split = split;
  nodes_[static_cast<std::size_t>(id)].left = left;
  nodes_[static_cast<std::size_t>(id)].right = right;
  return id;
}

template <class Visitor>
void KdTree::search(std::int32_t id, const Eigen::Vector3d& q, Visitor& visit,
                    double& bound) const {
  const Node& node = nodes_[static_cast<std::size_t>(id)];
  if (node.axis < 0) {
    for (std::uint32_t i = node.begin; i < node.end; ++i) {
      const std::uint32_t index = order_[i];
      visit(Neighbor{index, (points_[index] - q).squaredNorm()}, bound);
    }
    return;
  }
  const double delta = q[node.axis] - node.split;
  const std::int32_t near = delta < 0.0 ? node.left : node.right;
  const std::int32_t far = delta < 0.0 ? node.right : node.left;
  search(near, q, visit, bound);
  // Points equal to the split value sit on either side, so the far side is visited on a tie.
  if (delta * delta <= bound) search(far, q, visit, bound);
}

std::vector<Neighbor> KdTree::knn(const Eigen::Vector3d& query, std::size_t k) const {
  std::vector<Neighbor> heap;  // max-heap by `closer`: the worst kept neighbour on top
  if (k == 0 || points_.empty()) return heap;
  heap.reserve(k + 1);
  double bound = std::numeric_limits<double>::infinity();
  auto visit = [&](const Neighbor& n, double& b) {
    if (heap.size() == k && !closer(n, heap.front())) return;
    heap.push_back(n);
    std::push_heap(heap.begin(), heap.end(), closer);
    if (heap.size() > k) {
      std::pop_heap(heap.begin(), heap.end(), closer);
      heap.pop_back();
    }
    if (heap.size() == k) b = heap.front().squared_distance;
  };
  search(0, query, visit, bound);
  std::sort_heap(heap.begin(), heap.end(), closer);
  return heap;
}

Neighbor KdTree::nearest(const Eigen::Vector3d& query, double max_distance) const {
  Neighbor best{UINT32_MAX, max_distance * max_distance};
  if (points_.empty()) return best;
  double bound = best.squared_distance;
  auto visit = [&](const Neighbor& n, double& b) {
    if (closer(n, best)) {  // the sentinel's index UINT32_MAX loses every tie: the gate is inclusive
      best = n;
      b = n.squared_distance;
    }
  };
  search(0, query, visit, bound);
  return best;
}

}  // namespace concord::geometry
