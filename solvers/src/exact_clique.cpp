// The `exact` solver: bitset branch and bound in the MCS/BBMC family.
//
// 1. Degeneracy (smallest-last) order and core numbers; the greedy clique is the lower bound
//    and max_core + 1 the first upper bound. Vertices of core number < |best| cannot be in a
//    larger clique and are dropped.
// 2. The rest are renumbered so that the last-removed (densest) vertices come first, and the
//    search runs on their bitset rows: each node greedily colours its candidate set P (colour
//    classes are independent sets, so a clique takes at most one vertex per class) and branches
//    on vertices from the highest colour down, pruning as soon as |C| + colour <= |best|.
// 3. Anytime: the clock is read every 256 nodes. When the limit hits, the best clique found is
//    returned with a valid upper bound: the root branches left unexplored all have colour at
//    most that of the root branch being explored, so no unseen clique is larger than it.
#include <algorithm>
#include <bit>
#include <limits>

#include "complement_search.h"
#include "concord/solvers/clique_solvers.h"
#include "concord/solvers/degeneracy.h"
#include "greedy_clique.h"
#include "timed_solver.h"

namespace concord::solvers {
namespace {

// Re-NUMBER costs O(classes^2 x words) per vertex it tries to move. It pays off on dense graphs
// of moderate clique number (DIMACS brock/san/sanr: 2-5x fewer nodes); on registration graphs
// with cliques of hundreds or thousands of inliers the plain colouring bound is already tight
// and Re-NUMBER would dominate the run time (N = 5000 at 50% outliers: 0.1 s -> 24 s), so it is
// only used while the incumbent needs fewer than this many kept classes.
constexpr std::size_t kMaxRenumberClasses = 128;

class BranchAndBound {
 public:
  // max_clique_size bounds the recursion depth (max_core + 1 suffices).
  BranchAndBound(const ConsistencyGraph& graph, const std::vector<std::size_t>& vertices,
                 std::size_t best_size, std::size_t max_clique_size, double time_limit_s,
                 std::uint64_t node_limit)
      : m_(vertices.size()),
        words_((vertices.size() + 63) / 64),
        adjacency_(m_ * words_, 0),
        best_size_(best_size),
        time_limit_s_(time_limit_s),
        node_limit_(node_limit) {
    // Per-depth scratch, allocated once: frames hold references into these, so the outer
    // vectors must never reallocate during the search.
    const std::size_t depth_cap = std::min(m_, max_clique_size) + 1;
    order_stack_.resize(depth_cap);
    colour_stack_.resize(depth_cap);
    child_stack_.assign(depth_cap, std::vector<std::uint64_t>(words_, 0));
    // Induced subgraph on `vertices`, renumbered 0..m-1 in the given order.
    std::vector<std::size_t> local(graph.num_vertices(), m_);
    for (std::size_t i = 0; i < m_; ++i) local[vertices[i]] = i;
    for (std::size_t i = 0; i < m_; ++i) {
      for (const std::size_t u : graph.neighbors(vertices[i])) {
        const std::size_t j = local[u];
        if (j < m_) adjacency_[i * words_ + (j >> 6)] |= std::uint64_t{1} << (j & 63);
      }
    }
  }

  // Runs the search; returns local indices of the best clique found that beats the initial
  // best_size (empty if none does).
  void run() {
    std::vector<std::uint64_t> root(words_, 0);
    for (std::size_t i = 0; i < m_; ++i) root[i >> 6] |= std::uint64_t{1} << (i & 63);
    current_.reserve(m_);
    expand(0, root);
  }

  bool timed_out() const { return timed_out_; }
  std::size_t root_bound() const { return root_bound_; }
  std::uint64_t nodes() const { return nodes_; }
  std::size_t best_size() const { return best_size_; }
  const std::vector<std::size_t>& best_local() const { return best_local_; }

 private:
  const std::uint64_t* adj(std::size_t v) const { return adjacency_.data() + v * words_; }

  // Counts the node against the budget; reads the clock every 256 nodes when there is a limit.
  bool check_time() {
    if (node_limit_ > 0 && nodes_ >= node_limit_) timed_out_ = true;
    if ((++nodes_ & 255) != 0 || time_limit_s_ <= 0.0) return timed_out_;
    if (clock_.seconds() >= time_limit_s_) timed_out_ = true;
    return timed_out_;
  }

  // Greedy sequential colouring of P, class by class; fills order/colour with the vertices
  // whose colour can still beat the incumbent (colour >= kmin), in non-decreasing colour.
  // Re-NUMBER (Tomita's MCS): a vertex about to get a colour >= kmin is instead moved into a
  // lower class when it has no neighbour there, or exactly one neighbour w that can itself move
  // to another lower class; it then needs no branch at all. Returns the colours used.
  std::size_t colour(const std::vector<std::uint64_t>& p, std::size_t kmin,
                     std::vector<std::size_t>& order, std::vector<std::size_t>& colours) {
    order.clear();
    colours.clear();
    uncoloured_ = p;
    const std::size_t low_classes = kmin > 1 ? kmin - 1 : 0;  // classes 1..kmin-1 are kept
    if (classes_.size() < low_classes * words_) classes_.resize(low_classes * words_);
    std::fill(classes_.begin(),
              classes_.begin() + static_cast<std::ptrdiff_t>(low_classes * words_), 0);
    std::size_t k = 0;
    std::size_t remaining = 0;
    for (const std::uint64_t w : uncoloured_) remaining += w != 0;  // non-empty words
    while (remaining > 0) {
      ++k;
      klass_ = uncoloured_;
      for (std::size_t word = 0; word < words_; ++word) {
        while (klass_[word] != 0) {
          const std::size_t v =
              64 * word + static_cast<std::size_t>(std::countr_zero(klass_[word]));
          const std::uint64_t bit = std::uint64_t{1} << (v & 63);
          uncoloured_[word] &= ~bit;
          klass_[word] &= ~bit;
          remaining -= uncoloured_[word] == 0;
          if (k >= kmin && low_classes >= 2 && low_classes <= kMaxRenumberClasses &&
              renumber(v, low_classes)) {
            continue;
          }
          const std::uint64_t* row = adj(v);
          for (std::size_t k2 = word; k2 < words_; ++k2) klass_[k2] &= ~row[k2];
          if (k < kmin) {
            classes_[(k - 1) * words_ + word] |= bit;
          } else {
            order.push_back(v);
            colours.push_back(k);
          }
        }
      }
    }
    return k;
  }

  // Tries to place v into one of the kept classes 0..low_classes-1 (see colour()).
  bool renumber(std::size_t v, std::size_t low_classes) {
    const std::uint64_t* row_v = adj(v);
    const std::uint64_t bit_v = std::uint64_t{1} << (v & 63);
    for (std::size_t k1 = 0; k1 < low_classes; ++k1) {
      std::uint64_t* class1 = classes_.data() + k1 * words_;
      // The single neighbour of v in class k1, if there is exactly one.
      std::size_t conflicts = 0, w = 0;
      for (std::size_t word = 0; word < words_ && conflicts < 2; ++word) {
        const std::uint64_t inter = class1[word] & row_v[word];
        if (inter == 0) continue;
        conflicts += (inter & (inter - 1)) == 0 ? 1 : 2;  // one bit, or more
        w = 64 * word + static_cast<std::size_t>(std::countr_zero(inter));
      }
      if (conflicts == 0) {
        class1[v >> 6] |= bit_v;
        return true;
      }
      if (conflicts != 1) continue;
      const std::uint64_t* row_w = adj(w);
      for (std::size_t k2 = k1 + 1; k2 < low_classes; ++k2) {
        std::uint64_t* class2 = classes_.data() + k2 * words_;
        bool independent = true;
        for (std::size_t word = 0; word < words_ && independent; ++word) {
          independent = (class2[word] & row_w[word]) == 0;
        }
        if (!independent) continue;
        const std::uint64_t bit_w = std::uint64_t{1} << (w & 63);
        class1[w >> 6] &= ~bit_w;
        class2[w >> 6] |= bit_w;
        class1[v >> 6] |= bit_v;
        return true;
      }
    }
    return false;
  }

  void expand(std::size_t depth, std::vector<std::uint64_t>& p) {
    if (check_time()) return;
    std::vector<std::size_t>& order = order_stack_[depth];
    std::vector<std::size_t>& colours = colour_stack_[depth];
    const std::size_t size_c = current_.size();
    const std::size_t kmin = best_size_ >= size_c ? best_size_ - size_c + 1 : 1;
    const std::size_t used = colour(p, kmin, order, colours);
    if (depth == 0) root_bound_ = used;
    for (std::size_t idx = order.size(); idx-- > 0;) {
      if (size_c + colours[idx] <= best_size_) return;
      if (depth == 0) root_bound_ = colours[idx];
      const std::size_t v = order[idx];
      std::vector<std::uint64_t>& child = child_stack_[depth];
      const std::uint64_t* row = adj(v);
      bool any = false;
      for (std::size_t k = 0; k < words_; ++k) {
        child[k] = p[k] & row[k];
        any |= child[k] != 0;
      }
      current_.push_back(v);
      if (!any) {
        if (current_.size() > best_size_) {
          best_size_ = current_.size();
          best_local_ = current_;
        }
      } else {
        expand(depth + 1, child);
      }
      current_.pop_back();
      if (timed_out_) return;
      p[v >> 6] &= ~(std::uint64_t{1} << (v & 63));
    }
  }

  std::size_t m_;
  std::size_t words_;
  std::vector<std::uint64_t> adjacency_;
  std::size_t best_size_;
  std::vector<std::size_t> best_local_;
  std::vector<std::size_t> current_;
  std::vector<std::vector<std::size_t>> order_stack_, colour_stack_;
  std::vector<std::vector<std::uint64_t>> child_stack_;
  std::vector<std::uint64_t> uncoloured_, klass_, classes_;
  double time_limit_s_;
  std::uint64_t node_limit_;
  Stopwatch clock_;
  bool timed_out_ = false;
  std::size_t root_bound_ = std::numeric_limits<std::size_t>::max();
  std::uint64_t nodes_ = 0;
};

// The status of a search stopped by its time limit or node budget, naming which.
Status budget_status(const CliqueOptions& options, std::uint64_t nodes) {
  const bool by_nodes = options.node_limit > 0 && nodes >= options.node_limit;
  return Status(StatusCode::kTimeLimit,
                (by_nodes ? "node limit of " + std::to_string(options.node_limit)
                          : "time limit of " + std::to_string(options.time_limit_s) + " s") +
                    " reached; clique is the best found so far");
}

class ExactCliqueSolver final : public TimedCliqueSolver {
 public:
  explicit ExactCliqueSolver(ExactMethod method) : method_(method) {}
  std::string name() const override {
    switch (method_) {
      case ExactMethod::kColouring:
        return "exact-colour";
      case ExactMethod::kComplement:
        return "exact-mis";
      case ExactMethod::kAuto:
        break;
    }
    return "exact";
  }
  bool is_exact() const override { return true; }

  void run(const ConsistencyGraph& graph, const CliqueOptions& options, const Stopwatch& clock,
           CliqueResult& result) const override {
    const Degeneracy degeneracy = compute_degeneracy(graph);
    result.vertices = greedy_max_clique(graph, degeneracy, kGreedyRestarts);
    const std::size_t core_bound = graph.num_vertices() == 0 ? 0 : degeneracy.max_core + 1;
    result.upper_bound = core_bound;
    const bool complement = method_ == ExactMethod::kComplement ||
                            (method_ == ExactMethod::kAuto && prefers_complement_search(graph));
    if (result.vertices.size() < core_bound && complement) {
      const ComplementSearchResult search =
          max_clique_by_complement(graph, result.vertices.size(), options, clock);
      if (!search.clique.empty()) result.vertices = search.clique;
      result.nodes_explored = search.nodes;
      result.upper_bound = std::min(core_bound, search.upper_bound);
      if (search.timed_out) result.status = budget_status(options, search.nodes);
    } else if (result.vertices.size() < core_bound) {
      // Densest first: reverse removal order, keeping only vertices that could beat the bound.
      std::vector<std::size_t> candidates;
      const std::size_t lower = result.vertices.size();
      for (auto it = degeneracy.removal_order.rbegin(); it != degeneracy.removal_order.rend();
           ++it) {
        if (degeneracy.core_number[*it] >= lower) candidates.push_back(*it);
      }
      const double remaining_time =
          options.time_limit_s > 0.0 ? std::max(1e-9, options.time_limit_s - clock.seconds()) : 0.0;
      BranchAndBound search(graph, candidates, lower, core_bound, remaining_time,
                            options.node_limit);
      search.run();
      if (!search.best_local().empty()) {
        result.vertices.clear();
        for (const std::size_t i : search.best_local()) result.vertices.push_back(candidates[i]);
        std::sort(result.vertices.begin(), result.vertices.end());
      }
      result.nodes_explored = search.nodes();
      if (search.timed_out()) {
        result.upper_bound =
            std::max(result.vertices.size(), std::min(core_bound, search.root_bound()));
        result.status = budget_status(options, search.nodes());
      } else {
        result.upper_bound = result.vertices.size();
      }
    } else {
      result.upper_bound = result.vertices.size();
    }
    result.proven_optimal = result.upper_bound == result.vertices.size();
  }

 private:
  ExactMethod method_;
};

}  // namespace

std::unique_ptr<MaxCliqueSolver> make_exact_clique_solver(ExactMethod method) {
  return std::make_unique<ExactCliqueSolver>(method);
}

}  // namespace concord::solvers
