#include "concord/geometry/kdtree.h"

#include <algorithm>
#include <functional>

namespace concord::geometry {
namespace {

// Larger leaves trade distance computations (cheap, contiguous) for node visits (a branch the
// CPU cannot predict each): measured on the 0.25 m Velodyne clouds (6147 points), 12 against 8
// takes 10% off nearest-neighbour association and 4-5% off the k = 20 member queries of the
// covariances; 16 is no better than 12.
constexpr std::uint32_t kLeafSize = 12;

// Orders neighbours by distance, then index: the deterministic tie-break.
inline bool closer(const Neighbor& a, const Neighbor& b) {
  return a.squared_distance < b.squared_distance ||
         (a.squared_distance == b.squared_distance && a.index < b.index);
}

// The cell distance is summed in a different order from a point's squared norm, so it may round
// up by a few ulps; a cell exactly at the bound (a tie) must still be visited.
constexpr double kCellSlack = 1.0 + 1e-12;

// Inserts n into `out`, which stays sorted by closer() and at most k long.
void offer(std::vector<Neighbor>& out, std::size_t k, const Neighbor& n) {
  std::size_t j = out.size();
  if (j == k) {
    if (!closer(n, out.back())) return;
    --j;  // the worst is dropped
  } else {
    out.push_back(n);
  }
  // Shift the farther ones back: by distance first, then, among equal distances, by index.
  const double d2 = n.squared_distance;
  for (; j > 0 && out[j - 1].squared_distance > d2; --j) out[j] = out[j - 1];
  for (; j > 0 && out[j - 1].squared_distance == d2 && out[j - 1].index > n.index; --j) {
    out[j] = out[j - 1];
  }
  out[j] = n;
}

}  // namespace

KdTree::KdTree(const std::vector<Eigen::Vector3d>& points) {
  std::vector<std::uint32_t> order(points.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  nodes_.reserve(2 * points.size() / kLeafSize + 2);
  if (!points.empty()) build(points, order, 0, static_cast<std::uint32_t>(points.size()));
  leaf_points_.reserve(points.size());
  for (const std::uint32_t i : order) leaf_points_.push_back(points[i]);
  leaf_index_ = std::move(order);
  leaf_x_.reserve(points.size());
  leaf_y_.reserve(points.size());
  leaf_z_.reserve(points.size());
  for (const Eigen::Vector3d& p : leaf_points_) {
    leaf_x_.push_back(p.x());
    leaf_y_.push_back(p.y());
    leaf_z_.push_back(p.z());
  }
  leaf_position_.resize(leaf_index_.size());
  for (std::uint32_t i = 0; i < leaf_index_.size(); ++i) leaf_position_[leaf_index_[i]] = i;
}

std::int32_t KdTree::build(const std::vector<Eigen::Vector3d>& points,
                           std::vector<std::uint32_t>& order, std::uint32_t begin,
                           std::uint32_t end) {
  const auto id = static_cast<std::int32_t>(nodes_.size());
  nodes_.push_back({begin, end});
  if (end - begin <= kLeafSize) return id;
  Eigen::Vector3d lo = points[order[begin]], hi = lo;
  for (std::uint32_t i = begin; i < end; ++i) {
    lo = lo.cwiseMin(points[order[i]]);
    hi = hi.cwiseMax(points[order[i]]);
  }
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  if (hi[axis] == lo[axis]) return id;  // all points equal: keep as one leaf
  const std::uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                   [&](std::uint32_t a, std::uint32_t b) {
                     return points[a][axis] < points[b][axis] ||
                            (points[a][axis] == points[b][axis] && a < b);
                   });
  const double split = points[order[mid]][axis];
  const std::int32_t left = build(points, order, begin, mid);
  const std::int32_t right = build(points, order, mid, end);
  Node& node = nodes_[static_cast<std::size_t>(id)];
  node.axis = axis;
  node.split = split;
  node.left = left;
  node.right = right;
  return id;
}

template <class Visit>
void KdTree::search(const Eigen::Vector3d& query, double bound, Visit&& visit) const {
  if (nodes_.empty()) return;
  double offset[3] = {0.0, 0.0, 0.0};
  descend(0, query, visit, bound, offset);
}

template <class Visit>
void KdTree::descend(std::int32_t id, const Eigen::Vector3d& query, Visit& visit, double& bound,
                     double offset[3]) const {
  const Node& node = nodes_[static_cast<std::size_t>(id)];
  if (node.axis < 0) {
    // All of the leaf's distances first, from coordinate arrays: a loop the compiler
    // vectorises, apart from the visits that depend on the bound. The same operations in the
    // same order as (p - q).squaredNorm(), so the same bits.
    // (A leaf of identical points may exceed kLeafSize: chunks.)
    const double qx = query.x(), qy = query.y(), qz = query.z();
    for (std::uint32_t first = node.begin; first < node.end; first += kLeafSize) {
      double d2[kLeafSize];
      const std::uint32_t count = std::min(kLeafSize, node.end - first);
      const double* __restrict x = leaf_x_.data() + first;
      const double* __restrict y = leaf_y_.data() + first;
      const double* __restrict z = leaf_z_.data() + first;
      for (std::uint32_t j = 0; j < count; ++j) {
        const double dx = x[j] - qx, dy = y[j] - qy, dz = z[j] - qz;
        d2[j] = dx * dx + dy * dy + dz * dz;
      }
      for (std::uint32_t j = 0; j < count; ++j) {
        if (d2[j] <= bound) visit(first + j, d2[j], bound);
      }
    }
    return;
  }
  const double delta = query[node.axis] - node.split;
  descend(delta < 0.0 ? node.left : node.right, query, visit, bound, offset);
  // The far cell lies beyond the split plane: its distance along this axis is |delta| (at least
  // the parent cell's, since the split lies inside the parent). Points equal to the split value
  // sit on either side, so the far side is visited on a tie.
  const double saved = offset[node.axis];
  offset[node.axis] = delta;
  const double cell2 = offset[0] * offset[0] + offset[1] * offset[1] + offset[2] * offset[2];
  if (cell2 <= bound * kCellSlack) {
    descend(delta < 0.0 ? node.right : node.left, query, visit, bound, offset);
  }
  offset[node.axis] = saved;
}

std::vector<Neighbor> KdTree::knn(const Eigen::Vector3d& query, std::size_t k) const {
  std::vector<Neighbor> out;
  knn(query, k, out);
  return out;
}

void KdTree::knn(const Eigen::Vector3d& query, std::size_t k, std::vector<Neighbor>& out) const {
  knn_within(query, k, std::numeric_limits<double>::infinity(), out);
}

void KdTree::knn_within(const Eigen::Vector3d& query, std::size_t k, double bound,
                        std::vector<Neighbor>& out) const {
  out.clear();
  k = std::min(k, leaf_points_.size());
  if (k == 0) return;
  out.reserve(k);
  // The caller's bound until k are found, then the k-th distance.
  search(query, bound, [&](std::uint32_t position, double d2, double& b) {
    offer(out, k, Neighbor{leaf_index_[position], d2});
    if (out.size() == k) b = out.back().squared_distance;
  });
}

void KdTree::for_each_member_knn(
    std::size_t k,
    const std::function<void(std::uint32_t, const std::vector<Neighbor>&)>& visit) const {
  k = std::min(k, leaf_points_.size());
  if (k == 0) return;
  std::vector<Neighbor> row;
  // In leaf order consecutive queries are neighbours, so the previous query's k neighbours are
  // k distinct points near this one: the farthest of them bounds this query's k-th distance
  // from the start, and the search prunes from its first cell on instead of only once k points
  // are found. Any upper bound gives the same row.
  std::vector<std::uint32_t> previous;  // leaf positions of the previous row
  previous.reserve(k);
  for (std::uint32_t position = 0; position < leaf_points_.size(); ++position) {
    const Eigen::Vector3d& query = leaf_points_[position];
    double bound = std::numeric_limits<double>::infinity();
    if (!previous.empty()) {
      bound = 0.0;
      for (const std::uint32_t p : previous) {
        bound = std::max(bound, (leaf_points_[p] - query).squaredNorm());
      }
    }
    knn_within(query, k, bound, row);
    visit(leaf_index_[position], row);
    previous.clear();
    for (const Neighbor& n : row) previous.push_back(leaf_position_[n.index]);
  }
}

Neighbor KdTree::nearest(const Eigen::Vector3d& query, double max_distance,
                         std::uint32_t hint) const {
  Neighbor best{UINT32_MAX, max_distance * max_distance};
  if (hint < leaf_position_.size()) {
    const Neighbor guess{hint, (leaf_points_[leaf_position_[hint]] - query).squaredNorm()};
    if (guess.squared_distance <= best.squared_distance) best = guess;
  }
  // The sentinel's index UINT32_MAX loses every tie: the gate is inclusive.
  search(query, best.squared_distance, [&](std::uint32_t position, double d2, double& bound) {
    const Neighbor n{leaf_index_[position], d2};
    if (closer(n, best)) {
      best = n;
      bound = n.squared_distance;
    }
  });
  return best;
}

}  // namespace concord::geometry
