#include "complement_search.h"

#include <algorithm>
#include <bit>
#include <span>

namespace concord::solvers {
namespace {

// Domination is tested from the low-degree side: a vertex u of degree <= this dominates its
// neighbour v when N(u) \ {v} is inside N(v). Bounding d keeps one test at O(d^2 log) while
// still catching the hubs (high-degree v) that the rule exists to delete.
constexpr std::uint32_t kMaxDominatorDegree = 16;

constexpr std::uint32_t kNone = 0xffffffffu;
constexpr std::size_t kChanged = static_cast<std::size_t>(-1);
constexpr std::size_t kEnough = static_cast<std::size_t>(-2);

// A graph as adjacency lists in one array (compressed sparse rows): row v is
// items[start[v] .. start[v + 1]), ascending. One allocation per graph instead of one per vertex,
// which was a third of a warm-started PCM call's time.
struct Adjacency {
  std::vector<std::uint32_t> start{0};
  std::vector<std::uint32_t> items;

  std::size_t size() const { return start.size() - 1; }
  std::span<const std::uint32_t> operator[](std::size_t v) const {
    return {items.data() + start[v], items.data() + start[v + 1]};
  }
  // Appends the next vertex's row: call once per vertex, in order, after pushing its items.
  void end_row() { start.push_back(static_cast<std::uint32_t>(items.size())); }
};

class IndependentSetSearch {
 public:
  IndependentSetSearch(Adjacency adjacency, std::size_t lower_bound, const CliqueOptions& options,
                       const Stopwatch& clock)
      : adj_(std::move(adjacency)),
        alive_(adj_.size(), 1),
        degree_(adj_.size()),
        alive_count_(adj_.size()),
        queued_(adj_.size(), 0),
        best_size_(lower_bound),
        time_limit_s_(options.time_limit_s),
        node_limit_(options.node_limit),
        clock_(clock) {
    for (std::size_t v = 0; v < adj_.size(); ++v) {
      degree_[v] = static_cast<std::uint32_t>(adj_[v].size());
      enqueue(static_cast<std::uint32_t>(v));
    }
  }

  void run() { search(true); }

  const std::vector<std::uint32_t>& best() const { return best_; }
  std::size_t root_bound() const { return root_bound_; }
  bool timed_out() const { return timed_out_; }
  std::uint64_t nodes() const { return nodes_; }

 private:
  void enqueue(std::uint32_t v) {
    if (!queued_[v]) {
      queued_[v] = 1;
      queue_.push_back(v);
    }
  }

  void remove(std::uint32_t v) {
    alive_[v] = 0;
    --alive_count_;
    trail_.push_back(v);
    for (const std::uint32_t u : adj_[v]) {
      if (alive_[u]) {
        --degree_[u];
        enqueue(u);
      }
    }
  }

  void take(std::uint32_t v) {
    taken_.push_back(v);
    remove(v);
    for (const std::uint32_t u : adj_[v]) {
      if (alive_[u]) remove(u);
    }
  }

  // Restores the state to when the trail had `mark` entries (reverse order of removal).
  void undo(std::size_t mark) {
    while (trail_.size() > mark) {
      const std::uint32_t v = trail_.back();
      trail_.pop_back();
      for (const std::uint32_t u : adj_[v]) {
        if (alive_[u]) ++degree_[u];
      }
      alive_[v] = 1;
      ++alive_count_;
    }
    for (const std::uint32_t v : queue_) queued_[v] = 0;
    queue_.clear();
  }

  bool adjacent(std::uint32_t a, std::uint32_t b) const {
    const std::span<const std::uint32_t> row = adj_[a].size() <= adj_[b].size() ? adj_[a] : adj_[b];
    const std::uint32_t other = adj_[a].size() <= adj_[b].size() ? b : a;
    return std::binary_search(row.begin(), row.end(), other);
  }

  // Deletes every neighbour that u dominates; takes u once it is isolated (then N(u) was a
  // clique, the simplicial rule).
  void reduce_at(std::uint32_t u) {
    if (degree_[u] > kMaxDominatorDegree) return;
    bool removed = true;
    while (removed && degree_[u] > 0) {
      removed = false;
      for (const std::uint32_t v : adj_[u]) {
        if (!alive_[v] || degree_[v] < degree_[u]) continue;
        bool dominated = true;
        for (const std::uint32_t w : adj_[u]) {
          if (w != v && alive_[w] && !adjacent(v, w)) {
            dominated = false;
            break;
          }
        }
        if (dominated) {
          remove(v);
          removed = true;
          break;
        }
      }
    }
    if (degree_[u] == 0) take(u);
  }

  // Degree/domination rules and the LP reduction until neither changes anything; returns the
  // LP value of the remaining graph.
  std::size_t reduce_fully() {
    while (true) {
      reduce();
      if (alive_count_ == 0) return 0;
      const std::size_t lp = lp_reduce();
      if (lp != kChanged) return lp;
    }
  }

  void reduce() {
    while (!queue_.empty()) {
      const std::uint32_t u = queue_.back();
      queue_.pop_back();
      queued_[u] = 0;
      if (alive_[u]) reduce_at(u);
    }
  }

  // Vertex-cover LP of the alive subgraph through its bipartite double cover B (left copy v,
  // right copy v', an edge v-u' for every edge vu): a maximum matching of B (Hopcroft-Karp) and
  // Koenig's cover C give the optimal half-integral LP x_v = ([v in C] + [v' in C]) / 2, whose
  // value is |matching| / 2. Nemhauser-Trotter: some maximum independent set contains every
  // x = 0 vertex and no x = 1 vertex, so both are settled here; returns the LP value of what is
  // left (the x = 1/2 vertices), from which alive - LP bounds the independent set.
  // With enough_matched > 0 it stops as soon as the matching reaches that size and returns
  // kEnough, settling nothing: any matching M bounds the LP from below by |M| / 2, so the caller
  // asking only whether alive - LP falls to its incumbent needs no more (the common case at the
  // root of a warm-started PCM search, where the rest of Hopcroft-Karp and Koenig's cover cost
  // as much again).
  std::size_t lp_reduce(std::size_t enough_matched = 0) {
    const std::uint32_t none = kNone;
    const std::size_t n = adj_.size();
    mate_left_.assign(n, none);
    mate_right_.assign(n, none);
    std::size_t matched = 0;
    // Greedy start, then augmenting phases. The greedy matches left vertices by ascending
    // degree, each to its free right neighbour of least degree (a low-degree vertex has few
    // chances, a high-degree one many): on warm-started PCM graphs it leaves fewer augmenting
    // paths than matching in index order (-15% of the complement search). Which maximum matching
    // results does not matter: Koenig's cover from free left vertices is the same for all.
    by_degree_.clear();
    for (std::uint32_t v = 0; v < n; ++v) {
      if (alive_[v]) by_degree_.push_back(v);
    }
    std::sort(by_degree_.begin(), by_degree_.end(), [&](std::uint32_t a, std::uint32_t b) {
      return degree_[a] != degree_[b] ? degree_[a] < degree_[b] : a < b;
    });
    for (const std::uint32_t v : by_degree_) {
      std::uint32_t pick = none;
      for (const std::uint32_t u : adj_[v]) {
        if (alive_[u] && mate_right_[u] == none && (pick == none || degree_[u] < degree_[pick])) {
          pick = u;
        }
      }
      if (pick != none) {
        mate_left_[v] = pick;
        mate_right_[pick] = v;
        ++matched;
      }
    }
    const auto enough = [&] { return enough_matched > 0 && matched >= enough_matched; };
    if (enough()) return kEnough;
    while (bfs_layers()) {
      for (std::uint32_t v = 0; v < n; ++v) {
        if (alive_[v] && mate_left_[v] == none && augment(v)) {
          ++matched;
          if (enough()) return kEnough;
        }
      }
    }
    // Koenig: Z = vertices reachable from free left vertices by alternating paths.
    in_z_left_.assign(n, 0);
    in_z_right_.assign(n, 0);
    std::vector<std::uint32_t>& stack = scratch_;
    stack.clear();
    for (std::uint32_t v = 0; v < n; ++v) {
      if (alive_[v] && mate_left_[v] == none) {
        in_z_left_[v] = 1;
        stack.push_back(v);
      }
    }
    while (!stack.empty()) {
      const std::uint32_t v = stack.back();
      stack.pop_back();
      for (const std::uint32_t u : adj_[v]) {
        if (!alive_[u] || in_z_right_[u]) continue;
        in_z_right_[u] = 1;
        const std::uint32_t w = mate_right_[u];
        if (w != none && !in_z_left_[w]) {
          in_z_left_[w] = 1;
          stack.push_back(w);
        }
      }
    }
    // Left copy outside Z and right copy inside Z are the cover: x_v = 0 iff v in Z on the
    // left and v' not in Z on the right; x_v = 1 iff the reverse.
    std::vector<std::uint32_t> zero, one;
    for (std::uint32_t v = 0; v < n; ++v) {
      if (!alive_[v]) continue;
      if (in_z_left_[v] && !in_z_right_[v]) zero.push_back(v);
      if (!in_z_left_[v] && in_z_right_[v]) one.push_back(v);
    }
    for (const std::uint32_t v : one) {
      if (alive_[v]) remove(v);
    }
    for (const std::uint32_t v : zero) {
      if (alive_[v]) take(v);
    }
    if (zero.empty() && one.empty()) return (matched + 1) / 2;
    return kChanged;
  }

  bool bfs_layers() {
    const std::size_t n = adj_.size();
    layer_.assign(n, kNone);
    std::vector<std::uint32_t>& frontier = scratch_;
    frontier.clear();
    for (std::uint32_t v = 0; v < n; ++v) {
      if (alive_[v] && mate_left_[v] == kNone) {
        layer_[v] = 0;
        frontier.push_back(v);
      }
    }
    // Layers stop at the first that reaches a free right vertex: the augmenting paths of a
    // phase are the shortest ones (Hopcroft-Karp), and exploring deeper layers cost most of the
    // matching's time on PCM graphs.
    std::uint32_t last_layer = kNone;
    for (std::size_t head = 0; head < frontier.size(); ++head) {
      const std::uint32_t v = frontier[head];
      if (layer_[v] > last_layer) break;
      for (const std::uint32_t u : adj_[v]) {
        if (!alive_[u]) continue;
        const std::uint32_t w = mate_right_[u];
        if (w == kNone) {
          last_layer = layer_[v];
        } else if (layer_[w] == kNone && last_layer == kNone) {
          layer_[w] = layer_[v] + 1;
          frontier.push_back(w);
        }
      }
    }
    return last_layer != kNone;
  }

  bool augment(std::uint32_t v) {
    for (const std::uint32_t u : adj_[v]) {
      if (!alive_[u]) continue;
      const std::uint32_t w = mate_right_[u];
      if (w == kNone || (layer_[w] == layer_[v] + 1 && augment(w))) {
        mate_left_[v] = u;
        mate_right_[u] = v;
        return true;
      }
    }
    layer_[v] = kNone;
    return false;
  }

  std::uint32_t max_degree_vertex() const {
    std::uint32_t best = 0, best_degree = 0;
    bool found = false;
    for (std::uint32_t v = 0; v < adj_.size(); ++v) {
      if (alive_[v] && (!found || degree_[v] > best_degree)) {
        best = v;
        best_degree = degree_[v];
        found = true;
      }
    }
    return best;
  }

  // The connected components of the alive part, each ascending, smallest first (ties by first
  // vertex); empty when it is connected. O(alive + edges).
  std::vector<std::vector<std::uint32_t>> alive_components() {
    const std::size_t n = adj_.size();
    seen_.assign(n, 0);
    std::vector<std::vector<std::uint32_t>> components;
    for (std::uint32_t start = 0; start < n; ++start) {
      if (!alive_[start] || seen_[start]) continue;
      std::vector<std::uint32_t> component{start};
      seen_[start] = 1;
      for (std::size_t head = 0; head < component.size(); ++head) {
        for (const std::uint32_t u : adj_[component[head]]) {
          if (alive_[u] && !seen_[u]) {
            seen_[u] = 1;
            component.push_back(u);
          }
        }
      }
      if (components.empty() && component.size() == alive_count_) return {};
      std::sort(component.begin(), component.end());
      components.push_back(std::move(component));
    }
    std::stable_sort(components.begin(), components.end(),
                     [](const auto& a, const auto& b) { return a.size() < b.size(); });
    return components;
  }

  // An independent set of a disconnected graph is one of each component, so alpha is the sum
  // of the components' and each is searched on its own, by a search over its induced subgraph
  // (this one's state is untouched): without this, branching interleaves the components and
  // the nodes multiply (j components whose LP bound is loose: 2^j nodes). The smaller ones are
  // solved first, to optimality; the largest last, asked only for more than the incumbent
  // leaves to it, so its own bounds prune as this search's would.
  void search_components(const std::vector<std::vector<std::uint32_t>>& components) {
    std::vector<std::uint32_t> found = taken_;
    for (std::size_t c = 0; c < components.size(); ++c) {
      const std::vector<std::uint32_t>& component = components[c];
      const bool last = c + 1 == components.size();
      const std::size_t need = last && best_size_ > found.size() ? best_size_ - found.size() : 0;
      for (std::size_t i = 0; i < component.size(); ++i) {
        local_[component[i]] = static_cast<std::uint32_t>(i);
      }
      Adjacency induced;
      induced.start.reserve(component.size() + 1);
      for (std::size_t i = 0; i < component.size(); ++i) {
        for (const std::uint32_t u : adj_[component[i]]) {
          if (alive_[u]) induced.items.push_back(local_[u]);  // ascending: ids keep their order
        }
        induced.end_row();
      }
      CliqueOptions options;
      options.time_limit_s = time_limit_s_;
      if (node_limit_ > 0) {
        if (nodes_ >= node_limit_) {
          timed_out_ = true;
          return;
        }
        options.node_limit = node_limit_ - nodes_;  // the parts share this search's budget
      }
      IndependentSetSearch part(std::move(induced), need, options, clock_);
      part.run();
      nodes_ += part.nodes();
      if (part.timed_out()) {
        timed_out_ = true;
        return;
      }
      if (part.best().empty()) return;  // the largest cannot make up what the incumbent needs
      for (const std::uint32_t v : part.best()) found.push_back(component[v]);
    }
    best_size_ = found.size();
    best_ = std::move(found);
  }

  // Every node costs O(alive + edges), so the clock (tens of ns) is read at each one.
  bool check_time() {
    if (node_limit_ > 0 && nodes_ >= node_limit_) timed_out_ = true;
    ++nodes_;
    if (time_limit_s_ <= 0.0) return timed_out_;
    if (clock_.seconds() >= time_limit_s_) timed_out_ = true;
    return timed_out_;
  }

  // Explores the current state and restores it before returning.
  void search(bool root) {
    if (check_time()) return;
    const std::size_t entry_trail = trail_.size();
    const std::size_t entry_taken = taken_.size();
    // The LP bound first: it costs one matching, while the domination rules cost O(d^2 log d)
    // per vertex, and on a PCM graph with a good incumbent (a warm start) it alone proves that
    // nothing larger exists. The bound taken + alive - ceil(|M| / 2) reaches the incumbent once
    // the matching M has 2 (taken + alive - best) - 1 edges, where the matching may stop.
    if (alive_count_ > 0) {
      const std::size_t excess =
          taken_.size() + alive_count_ > best_size_ ? taken_.size() + alive_count_ - best_size_ : 0;
      const std::size_t lp = excess == 0 ? 0 : lp_reduce(2 * excess - 1);
      if (excess == 0 || lp == kEnough ||
          (lp != kChanged && taken_.size() + alive_count_ - lp <= best_size_)) {
        if (root) root_bound_ = best_size_;
        undo(entry_trail);
        taken_.resize(entry_taken);
        return;
      }
    }
    std::size_t lp = reduce_fully();
    if (alive_count_ == 0) {
      if (taken_.size() > best_size_) {
        best_size_ = taken_.size();
        best_ = taken_;
      }
      if (root) root_bound_ = taken_.size();
    } else {
      const std::size_t bound = taken_.size() + alive_count_ - lp;
      if (root) root_bound_ = bound;
      if (bound > best_size_) {
        std::vector<std::vector<std::uint32_t>> components = alive_components();
        if (!components.empty()) {
          search_components(components);
        } else {
          const std::size_t reduced = trail_.size();
          const std::uint32_t v = max_degree_vertex();
          remove(v);
          search(false);
          undo(reduced);
          if (!timed_out_) {
            take(v);
            search(false);
            undo(reduced);
          }
        }
      }
    }
    undo(entry_trail);
    taken_.resize(entry_taken);
  }

  Adjacency adj_;
  std::vector<char> alive_;
  std::vector<std::uint32_t> degree_;
  std::size_t alive_count_;
  std::vector<std::uint32_t> trail_, taken_, best_, queue_;
  std::vector<char> queued_;
  std::vector<std::uint32_t> mate_left_, mate_right_, layer_, scratch_, by_degree_;
  std::vector<char> in_z_left_, in_z_right_, seen_;
  std::vector<std::uint32_t> local_ = std::vector<std::uint32_t>(adj_.size());
  std::size_t best_size_;
  std::size_t root_bound_ = 0;
  double time_limit_s_;
  std::uint64_t node_limit_;
  const Stopwatch& clock_;
  bool timed_out_ = false;
  std::uint64_t nodes_ = 0;
};

// The subset as a bit mask over the graph's vertices.
std::vector<std::uint64_t> subset_mask(const ConsistencyGraph& graph,
                                       const std::vector<std::size_t>& vertices) {
  std::vector<std::uint64_t> mask(graph.words_per_row(), 0);
  for (const std::size_t v : vertices) mask[v >> 6] |= std::uint64_t{1} << (v & 63);
  return mask;
}

// Twice the complement's edges inside the subset: O(|vertices| x words) by popcount.
std::size_t twice_complement_edges(const ConsistencyGraph& graph,
                                   const std::vector<std::size_t>& vertices,
                                   const std::vector<std::uint64_t>& mask) {
  const std::size_t m = vertices.size();
  std::size_t twice_edges = m * (m - 1);
  for (const std::size_t v : vertices) {
    const std::uint64_t* row = graph.row(v);
    for (std::size_t k = 0; k < mask.size(); ++k) {
      twice_edges -= static_cast<std::size_t>(std::popcount(row[k] & mask[k]));
    }
  }
  return twice_edges;
}

ComplementPlan plan_by_complement_degree(std::size_t m, std::size_t twice_edges) {
  if (m < 2) return ComplementPlan::kSkip;
  // Average complement degree at most 8 (measured in docs/benchmarks.md: below it the reductions
  // and the matching bound settle graphs on which colouring explores millions of nodes).
  if (twice_edges <= kComplementSearchMaxDegree * m) return ComplementPlan::kSearch;
  // Up to 32, a short probe: a registration graph (a planted clique of inliers, outliers
  // consistent with few others) at complement degree 12-18 is settled by the reductions in
  // 1-11 nodes, 3-5x faster than colouring's few hundred; a random graph there is not, and the
  // probe's kComplementProbeNodes nodes cost well under a millisecond at n = 200.
  if (twice_edges <= kComplementProbeMaxDegree * m) return ComplementPlan::kProbe;
  return ComplementPlan::kSkip;
}

}  // namespace

ComplementPlan plan_complement_search(const ConsistencyGraph& graph,
                                      const std::vector<std::size_t>& vertices) {
  if (vertices.size() < 2) return ComplementPlan::kSkip;
  return plan_by_complement_degree(
      vertices.size(), twice_complement_edges(graph, vertices, subset_mask(graph, vertices)));
}

ComplementPlan plan_complement_search(const ConsistencyGraph& graph) {
  const std::size_t n = graph.num_vertices();
  if (n < 2) return ComplementPlan::kSkip;
  return plan_by_complement_degree(n, n * (n - 1) - 2 * graph.num_edges());
}

ComplementSearchResult max_clique_by_complement(const ConsistencyGraph& graph,
                                                const std::vector<std::size_t>& vertices,
                                                std::size_t lower_bound,
                                                const CliqueOptions& options,
                                                const Stopwatch& clock) {
  const std::size_t m = vertices.size();
  const std::size_t words = graph.words_per_row();
  const std::vector<std::uint64_t> mask = subset_mask(graph, vertices);
  // Local index of each graph vertex in the subset: its rank among the subset's vertices.
  std::vector<std::uint32_t> local(graph.num_vertices(), kNone);
  for (std::size_t i = 0; i < m; ++i) local[vertices[i]] = static_cast<std::uint32_t>(i);
  Adjacency complement;
  complement.start.reserve(m + 1);
  complement.items.reserve(twice_complement_edges(graph, vertices, mask));
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t v = vertices[i];
    const std::uint64_t* row = graph.row(v);
    for (std::size_t k = 0; k < words; ++k) {
      for (std::uint64_t missing = ~row[k] & mask[k]; missing != 0; missing &= missing - 1) {
        const std::size_t u = 64 * k + static_cast<std::size_t>(std::countr_zero(missing));
        if (u != v) complement.items.push_back(local[u]);
      }
    }
    complement.end_row();
  }
  IndependentSetSearch search(std::move(complement), lower_bound, options, clock);
  search.run();
  ComplementSearchResult out;
  for (const std::uint32_t i : search.best()) out.clique.push_back(vertices[i]);
  std::sort(out.clique.begin(), out.clique.end());
  out.timed_out = search.timed_out();
  out.nodes = search.nodes();
  out.upper_bound = out.timed_out ? std::max(search.root_bound(), lower_bound)
                                  : std::max(out.clique.size(), lower_bound);
  return out;
}

}  // namespace concord::solvers
