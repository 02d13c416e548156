#include "concord/pose_graph/pose_graph.h"

#include <algorithm>
#include <deque>
#include <limits>
#include <map>
#include <string>

namespace concord::pose_graph {

namespace {

// The spanning tree of `tree` from pose 0, as each pose's parent edge, and the poses in the order
// their parent became final (a parent always comes before its children). A 0-1 breadth-first
// search: odometry edges cost 0 (odometry-first) or 1 (fewest edges), loop closures 1; among a
// pose's edges the odometry ones are explored first, so ties prefer odometry. With all costs 1
// this is the plain breadth-first search, the first pose to reach another being its parent.
struct SpanningTree {
  std::vector<std::size_t> parent_edge;  // edges.size() for pose 0 and unreached poses
  std::vector<std::size_t> order;        // reached poses, pose 0 first
};

SpanningTree spanning_tree(const PoseGraph& g, GuessTree tree) {
  const std::size_t n = g.num_poses(), none = g.edges.size();
  std::vector<std::vector<std::size_t>> incident(n);
  for (std::size_t e = 0; e < g.edges.size(); ++e) {
    incident[g.edges[e].from].push_back(e);
    incident[g.edges[e].to].push_back(e);
  }
  for (auto& list : incident) {
    std::stable_sort(list.begin(), list.end(), [&](std::size_t a, std::size_t b) {
      return g.edges[a].odometry > g.edges[b].odometry;
    });
  }
  const std::size_t odometry_cost = tree == GuessTree::kOdometryFirst ? 0 : 1;
  constexpr std::size_t kUnreached = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> cost(n, kUnreached);
  std::vector<bool> done(n, false);
  SpanningTree out;
  out.parent_edge.assign(n, none);
  std::deque<std::size_t> queue;
  cost[0] = 0;
  queue.push_back(0);
  while (!queue.empty()) {
    const std::size_t u = queue.front();
    queue.pop_front();
    if (done[u]) continue;  // a stale entry: u was reached again more cheaply
    done[u] = true;
    out.order.push_back(u);
    for (const std::size_t e : incident[u]) {
      const PoseGraph::Edge& edge = g.edges[e];
      const std::size_t v = edge.from == u ? edge.to : edge.from;
      const std::size_t step = edge.odometry ? odometry_cost : 1;
      if (done[v] || cost[u] + step >= cost[v]) continue;
      cost[v] = cost[u] + step;
      out.parent_edge[v] = e;
      if (step == 0) {
        queue.push_front(v);
      } else {
        queue.push_back(v);
      }
    }
  }
  return out;
}

}  // namespace

Result<std::vector<Eigen::Isometry3d>> compose_along_tree(const PoseGraph& g, GuessTree tree) {
  const std::size_t n = g.num_poses();
  if (n == 0) return invalid_input("pose graph has no poses");
  const SpanningTree t = spanning_tree(g, tree);
  if (t.order.size() != n) {
    std::vector<bool> reached(n, false);
    for (const std::size_t k : t.order) reached[k] = true;
    std::size_t first_missing = 0;
    while (reached[first_missing]) ++first_missing;
    return invalid_input("pose graph is disconnected: " + std::to_string(n - t.order.size()) +
                         " of " + std::to_string(n) + " poses (e.g. id " +
                         std::to_string(g.ids[first_missing]) + ") have no path of edges to id " +
                         std::to_string(g.ids[0]));
  }
  std::vector<Eigen::Isometry3d> poses(n, Eigen::Isometry3d::Identity());
  for (const std::size_t v : t.order) {
    if (v == 0) continue;
    const PoseGraph::Edge& edge = g.edges[t.parent_edge[v]];
    poses[v] = edge.to == v ? poses[edge.from] * edge.measurement
                            : poses[edge.to] * edge.measurement.inverse();
  }
  return poses;
}

Result<PoseGraph> make_pose_graph(const io::PoseGraphData& data) {
  PoseGraph g;
  g.dimension = data.dimension;
  std::map<long long, std::size_t> index;
  for (const auto& [id, pose] : data.vertices) index[id] = 0;
  for (const io::PoseGraphEdge& e : data.edges) {
    index[e.from] = 0;
    index[e.to] = 0;
  }
  if (index.empty()) return invalid_input("pose graph has no poses");
  for (auto& [id, k] : index) {
    k = g.ids.size();
    g.ids.push_back(id);
  }
  for (const io::PoseGraphEdge& e : data.edges) {
    PoseGraph::Edge edge;
    edge.from = index[e.from];
    edge.to = index[e.to];
    edge.measurement = e.measurement;
    edge.information = e.information;
    // No subtraction: ids span the 64-bit range (GTSAM symbol keys), where it could overflow.
    constexpr long long kMaxId = std::numeric_limits<long long>::max();
    edge.odometry =
        (e.from < kMaxId && e.to == e.from + 1) || (e.to < kMaxId && e.from == e.to + 1);
    edge.line = e.line;
    if (!edge.odometry) g.loop_closures.push_back(g.edges.size());
    g.edges.push_back(edge);
  }

  for (const auto& [id, line] : data.fixed) {
    const auto it = index.find(id);
    if (it == index.end()) {
      return invalid_input("line " + std::to_string(line) + ": FIX names vertex " +
                           std::to_string(id) + ", which has no pose");
    }
    g.fixed.push_back(it->second);
  }

  const std::size_t n = g.ids.size();
  g.initial.assign(n, Eigen::Isometry3d::Identity());
  if (!data.vertices.empty()) {
    for (std::size_t k = 0; k < n; ++k) {
      const auto it = data.vertices.find(g.ids[k]);
      if (it == data.vertices.end()) {
        return invalid_input("vertex " + std::to_string(g.ids[k]) +
                             " is used by an edge but has no VERTEX line");
      }
      g.initial[k] = it->second;
    }
  }
  const Result<std::vector<Eigen::Isometry3d>> tree =
      compose_along_tree(g, GuessTree::kFewestEdges);
  if (!tree.ok()) return tree.status();
  if (data.vertices.empty()) g.initial = *tree;
  return g;
}

std::vector<std::size_t> odometry_steps(const PoseGraph& graph) {
  const std::size_t n = graph.num_poses();
  std::vector<std::size_t> step(n > 0 ? n - 1 : 0, kNoStep);
  for (std::size_t i = 0; i < graph.edges.size(); ++i) {
    const PoseGraph::Edge& e = graph.edges[i];
    if (!e.odometry) continue;
    const std::size_t k = std::min(e.from, e.to);
    if (k + 1 < n && step[k] == kNoStep) step[k] = i;
  }
  return step;
}

std::vector<std::size_t> chain_of_poses(const PoseGraph& graph) {
  const std::vector<std::size_t> step = odometry_steps(graph);
  std::vector<std::size_t> chain(graph.num_poses(), 0);
  for (std::size_t k = 0; k + 1 < chain.size(); ++k) chain[k + 1] = chain[k] + (step[k] == kNoStep);
  return chain;
}

std::size_t odometry_chains(const PoseGraph& graph) {
  const std::vector<std::size_t> chain = chain_of_poses(graph);
  return chain.empty() ? 0 : chain.back() + 1;
}

std::size_t poses_without_odometry(const PoseGraph& graph) {
  const std::size_t n = graph.num_poses();
  const std::vector<std::size_t> step = odometry_steps(graph);
  std::size_t out = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const bool before = k > 0 && step[k - 1] != kNoStep;
    const bool after = k + 1 < n && step[k] != kNoStep;
    out += !before && !after;
  }
  return out;
}

io::PoseGraphData to_data(const PoseGraph& graph, const std::vector<Eigen::Isometry3d>& poses) {
  io::PoseGraphData out;
  out.dimension = graph.dimension;
  for (std::size_t k = 0; k < graph.ids.size(); ++k) out.vertices[graph.ids[k]] = poses[k];
  for (const PoseGraph::Edge& e : graph.edges) {
    io::PoseGraphEdge edge;
    edge.from = graph.ids[e.from];
    edge.to = graph.ids[e.to];
    edge.measurement = e.measurement;
    edge.information = e.information;
    edge.line = e.line;
    out.edges.push_back(edge);
  }
  for (const std::size_t k : graph.fixed) out.fixed.push_back({graph.ids[k], 0});
  return out;
}

}  // namespace concord::pose_graph
