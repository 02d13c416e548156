#include "concord/pose_graph/pose_graph.h"

#include <algorithm>
#include <map>
#include <queue>
#include <string>

namespace concord::pose_graph {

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
    edge.odometry = std::abs(e.to - e.from) == 1;
    edge.line = e.line;
    if (!edge.odometry) g.loop_closures.push_back(g.edges.size());
    g.edges.push_back(edge);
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
  // Connectivity (and the spanning-tree guess): breadth-first from pose 0, odometry edges
  // explored before loop closures.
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
  std::vector<bool> reached(n, false);
  std::queue<std::size_t> queue;
  reached[0] = true;
  queue.push(0);
  std::size_t count = 1;
  while (!queue.empty()) {
    const std::size_t u = queue.front();
    queue.pop();
    for (const std::size_t e : incident[u]) {
      const PoseGraph::Edge& edge = g.edges[e];
      const bool forward = edge.from == u;
      const std::size_t v = forward ? edge.to : edge.from;
      if (reached[v]) continue;
      reached[v] = true;
      ++count;
      if (data.vertices.empty()) {
        g.initial[v] =
            forward ? g.initial[u] * edge.measurement : g.initial[u] * edge.measurement.inverse();
      }
      queue.push(v);
    }
  }
  if (count != n) {
    std::size_t first_missing = 0;
    while (reached[first_missing]) ++first_missing;
    return invalid_input("pose graph is disconnected: " + std::to_string(n - count) + " of " +
                         std::to_string(n) + " poses (e.g. id " +
                         std::to_string(g.ids[first_missing]) + ") have no path of edges to id " +
                         std::to_string(g.ids[0]));
  }
  return g;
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
  return out;
}

}  // namespace concord::pose_graph
