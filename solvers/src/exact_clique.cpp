// The `exact` solver: bitset branch and bound in the MCS/BBMC family.
//
// 1. Degeneracy (smallest-last) order and core numbers; the greedy clique is the lower bound
//    and max_core + 1 the first upper bound. Vertices of core number < |best| cannot be in a
//    larger clique and are dropped.
// 2. The rest are renumbered so that the last-removed (densest) vertices come first, and the
//    search runs on their bitset rows. The root branches on each vertex with its neighbours at
//    earlier positions (expand_root_by_position). Every other node greedily colours its candidate
//    set P (colour classes are independent sets, so a clique takes at most one vertex per class)
//    and branches on vertices from the highest colour down, pruning as soon as |C| + colour <=
//    |best|. In dense graphs the branching vertices are then filtered by MaxSAT reasoning (Li &
//    Quan's MaxCLQ): unit propagation over the kept classes shows for many of them that they cannot
//    extend the clique beyond the incumbent, so they need no branch (prune_by_unit_propagation); in
//    the others Re-NUMBER moves some into kept classes.
//    A search still running after 20 000 nodes asks a local search for a better incumbent, and
//    restarts now and then in the other tie order of the degeneracy queues (kAlternateShare).
// 3. Anytime: the clock is read every 256 nodes. When the limit hits, the best clique found is
//    returned with a valid upper bound: every unseen clique ends at a root position not yet
//    done, and those positions' bounds are known.
#include <algorithm>
#include <bit>
#include <limits>

#include "clique_local_search.h"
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

// MaxSAT reasoning (prune_by_unit_propagation) needs unit classes to appear after a few
// choices, that is small colour classes. The search uses it on dense graphs (from
// kMaxSatMinDensity) and on any graph whose greedy colouring, in the search's vertex order, has
// at most kMaxSatMaxClassSize vertices per class on average. Measured on the DIMACS must tier:
// from density 0.9 it cuts run time 2-4x (sanr200_0.9, san400_0.9_1, gen200_p0.9_55, C125.9),
// and these have 2.0-3.05 vertices per class; so do PCM graphs with a large clique at moderate
// density (the radar Euclidean invariant: density 0.69, omega ~30% of the vertices, 2.8-3.5 per
// class), where the colouring bound alone took up to 0.8 million nodes and 10 s and MaxSAT proves
// them in 500-3000 nodes, 7-1000x faster (docs/benchmarks.md). At 5-9 per class and density below
// 0.8 (DSJC500_5, keller4, san400_0.7_*, johnson16-2-4, hamming8-4) it gains little or costs up to
// 1.5x, and the search uses Re-NUMBER instead, which with MaxSAT reasoning on only adds cost (the
// reasoning refutes what it would have moved). The density rule stays because the class count
// depends on the order: gen400_p0.9_75 has 3.05 per class in the degree queue's order and 4.8 in
// the complement queue's, where MaxSAT is what proves it.
constexpr double kMaxSatMinDensity = 0.8;
constexpr double kMaxSatMaxClassSize = 4.0;

// MaxSAT reasoning runs while the incumbent needs at most this many kept classes: its unit
// propagation costs O(kept classes x words) per branching vertex. PCM graphs of radar matches
// have cliques of 100-210; two with cliques of 188 and 192 (docs/benchmarks.md) take 4333 and
// 2002 nodes with the reasoning up to 512 classes against 51862 and 8619 capped at 128. Graphs
// with cliques in the thousands (registration at 50% outliers) reach this many kept classes only
// deep in a chain of one-node levels, where the reasoning prunes nothing: N = 5000 `exact-colour`
// 1.10-1.13 s against 1.00-1.04 s capped at 128 (interleaved runs; `exact` solves it by the
// complement in 10 ms).
constexpr std::size_t kMaxSatMaxClasses = 512;

// The root branches by position (expand_root_by_position) from this density, by colour below.
// Measured on the DIMACS must tier: from density 0.7 positions take 2-100x fewer nodes on the
// san/gen instances (their planted cliques sit together at the front of the degeneracy
// order) and 20% more on brock200_1; at 0.5 and on sparse registration graphs colours are
// 10-25% faster (N = 5000 at 99% outliers: 17 ms vs 41 ms), pruning most of the root at once.
constexpr double kPositionRootMinDensity = 0.7;

// The colouring search's node count depends on how the degeneracy order breaks ties, and
// heavily so on some graphs (DegeneracyQueue). Measured on the DIMACS must tier: the two
// queues' orders take about the same nodes on most instances, but gen400_p0.9_75 is proven in
// 33 thousand nodes in the complement queue's order and 1.9 million in the degree queue's;
// san400_0.9_1's maximum clique is found within 27 thousand nodes in the degree queue's order
// and not in 10 million in the other's (given it, that order proves it in 600); johnson16-2-4
// (a regular graph: every choice is a tie) takes 220 thousand and 380 thousand. Neither order
// is better in general, so the search runs in the degree queue's order and, once it runs long,
// restarts one in the other order now and then (race_alternate_order), each from the best
// clique either has found, with 1/kAlternateShare of the nodes the main search has spent. As
// the budgets double, the restarts together cost at most 2/kAlternateShare of the main search
// (25%), and a graph on which only the other order is fast is solved after about
// kAlternateShare times that order's nodes.
constexpr std::uint64_t kAlternateShare = 8;

// removed_by_ of the vertex unit propagation chose in a unit class: it was not removed, so a
// conflict's subset does not follow it (any value >= t would do; this one says what it is).
constexpr std::size_t kChosen = std::numeric_limits<std::size_t>::max();

class BranchAndBound {
 public:
  // max_clique_size bounds the recursion depth (max_core + 1 suffices).
  BranchAndBound(const ConsistencyGraph& graph, const std::vector<std::size_t>& vertices,
                 std::size_t best_size, std::size_t max_clique_size, double time_limit_s,
                 std::uint64_t node_limit)
      : graph_(graph),
        vertices_(vertices),
        local_(graph.num_vertices(), vertices.size()),
        m_(vertices.size()),
        words_((vertices.size() + 63) / 64),
        adjacency_(m_ * words_, 0),
        best_size_(best_size),
        max_clique_size_(max_clique_size),
        time_limit_s_(time_limit_s),
        node_limit_(node_limit) {
    // Per-depth scratch, allocated once: frames hold references into these, so the outer
    // vectors must never reallocate during the search.
    const std::size_t depth_cap = std::min(m_, max_clique_size) + 1;
    order_stack_.resize(depth_cap);
    class_of_.resize(m_);
    removed_by_.resize(m_);
    colour_stack_.resize(depth_cap);
    child_stack_.assign(depth_cap, std::vector<std::uint64_t>(words_, 0));
    // Induced subgraph on `vertices`, renumbered 0..m-1 in the given order.
    for (std::size_t i = 0; i < m_; ++i) local_[vertices[i]] = i;
    for (std::size_t i = 0; i < m_; ++i) {
      std::uint64_t* row = adjacency_.data() + i * words_;
      graph.for_each_neighbor(vertices[i], [&](std::size_t u) {
        const std::size_t j = local_[u];
        if (j < m_) row[j >> 6] |= std::uint64_t{1} << (j & 63);
      });
    }
    std::size_t edges_twice = 0;
    for (const std::uint64_t w : adjacency_)
      edges_twice += static_cast<std::size_t>(std::popcount(w));
    const double density =
        m_ >= 2 ? static_cast<double>(edges_twice) / static_cast<double>(m_ * (m_ - 1)) : 0.0;
    position_root_ = density >= kPositionRootMinDensity;
    use_maxsat_ = density >= kMaxSatMinDensity;
    if (!use_maxsat_ && m_ > 0) {
      const std::size_t classes = colour(all_vertices(), 1, order_stack_[0], colour_stack_[0]);
      use_maxsat_ = static_cast<double>(m_) <= kMaxSatMaxClassSize * static_cast<double>(classes);
    }
  }

  // Runs the search; returns local indices of the best clique found that beats the initial
  // best_size (empty if none does).
  void run() {
    std::vector<std::uint64_t> root = all_vertices();
    current_.reserve(m_);
    if (position_root_) {
      expand_root_by_position(root);
    } else {
      expand(0, root);
    }
  }

  // After `nodes` nodes, the local search is to look for a clique larger than the best so
  // far (`initial`, graph vertices, until the search finds a better one); the search goes on
  // with what it finds, so no work is lost.
  void improve_incumbent_after(std::uint64_t nodes, const std::vector<std::size_t>& initial,
                               const LocalSearchBudget& budget, const Stopwatch& clock) {
    improve_at_ = nodes;
    initial_ = initial;
    local_search_budget_ = budget;
    solve_clock_ = &clock;
  }

  // After `nodes` nodes, and again each time the node count doubles, a fresh search of the same
  // vertices in the order of `queue` runs from the best clique so far with a budget of
  // 1/kAlternateShare of this search's nodes; what it finds becomes the incumbent, and when it
  // finishes within its budget it has proven the incumbent optimal and this search stops.
  void race_alternate_order(std::uint64_t nodes, DegeneracyQueue queue) {
    next_alternate_at_ = nodes;
    alternate_queue_ = queue;
  }

  // True when the search stopped at its time limit or node budget (the clique may not be
  // maximum), false when it, or an alternate-order search, finished.
  bool timed_out() const { return timed_out_; }
  // Valid when timed out: no clique is larger than this or the best found.
  std::size_t root_bound() const { return std::min(root_bound_, alternate_bound_); }
  // Nodes of this search and of its alternate-order searches.
  std::uint64_t nodes() const { return nodes_ + alternate_nodes_; }
  std::size_t best_size() const { return best_size_; }
  const std::vector<std::size_t>& best_local() const { return best_local_; }

 private:
  const std::uint64_t* adj(std::size_t v) const { return adjacency_.data() + v * words_; }

  // The candidate set of the root: every vertex of the search.
  std::vector<std::uint64_t> all_vertices() const {
    std::vector<std::uint64_t> all(words_, 0);
    for (std::size_t i = 0; i < m_; ++i) all[i >> 6] |= std::uint64_t{1} << (i & 63);
    return all;
  }

  // Counts the node against the budget and the deadline. Returns whether the search is to stop.
  bool check_time() {
    if (improve_at_ > 0 && nodes_ == improve_at_) improve_incumbent();
    if (next_alternate_at_ > 0 && nodes_ == next_alternate_at_) run_alternate_order();
    if (node_limit_ > 0 && nodes() >= node_limit_) timed_out_ = true;
    ++nodes_;
    if (deadline_.expired()) timed_out_ = true;
    return stopped();
  }

  bool stopped() const { return timed_out_ || proven_by_alternate_; }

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
          if (!use_maxsat_ && k >= kmin && low_classes >= 2 && low_classes <= kMaxRenumberClasses &&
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

  // MaxSAT reasoning over the colouring (Li & Quan's MaxCLQ; Li, Jiang & Manya's incremental
  // form). Read the kept classes S_1..S_t (t = kmin - 1) and a unit {v} per branching vertex as
  // soft clauses "take one vertex of this set", with "not both" for every non-adjacent pair: a
  // clique satisfies exactly as many clauses as it has vertices. Unit propagation from {v}
  // that empties a class proves a subset of clauses jointly unsatisfiable; when the subsets of
  // the pruned vertices are pairwise disjoint, every clique in S_1..S_t plus the pruned
  // vertices misses at least one clause per pruned vertex, so it has at most t vertices, and
  // the pruned vertices need no branch of their own. Each found subset is consumed.
  // Keeps the unpruned branching vertices in order/colours and returns the highest colour of a
  // pruned one (0 if none), which the caller's colour bound must still account for.
  std::size_t prune_by_unit_propagation(std::size_t t, std::vector<std::size_t>& order,
                                        std::vector<std::size_t>& colours) {
    index_kept_classes(t);
    std::size_t kept = 0;
    std::size_t max_pruned_colour = 0;
    for (std::size_t idx = 0; idx < order.size(); ++idx) {
      if (refuted_by_unit_propagation(order[idx], t)) {
        max_pruned_colour = std::max(max_pruned_colour, colours[idx]);
        continue;
      }
      order[kept] = order[idx];
      colours[kept] = colours[idx];
      ++kept;
    }
    order.resize(kept);
    colours.resize(kept);
    return max_pruned_colour;
  }

  // Lists the members of the kept classes (classes_) and their union, the propagation's
  // starting state.
  void index_kept_classes(std::size_t t) {
    kept_.assign(words_, 0);
    class_start_.assign(t + 1, 0);
    class_size_.resize(t);
    singletons_.clear();
    members_.resize(m_);
    std::size_t* members = members_.data();
    std::size_t* class_of = class_of_.data();
    std::uint64_t* kept = kept_.data();
    std::size_t count = 0;
    for (std::size_t i = 0; i < t; ++i) {
      const std::uint64_t* klass = classes_.data() + i * words_;
      for (std::size_t w = 0; w < words_; ++w) {
        kept[w] |= klass[w];
        for (std::uint64_t bits = klass[w]; bits != 0; bits &= bits - 1) {
          const std::size_t u = 64 * w + static_cast<std::size_t>(std::countr_zero(bits));
          class_of[u] = i;
          members[count++] = u;
        }
      }
      class_start_[i + 1] = count;
      class_size_[i] = class_start_[i + 1] - class_start_[i];
      if (class_size_[i] == 1) singletons_.push_back(i);
    }
    subset_words_ = (t + 63) / 64;
    live_.resize(t);
    consumed_.assign(t, 0);
    subset_.assign(subset_words_, 0);
    units_.reserve(t);
  }

  // Unit propagation from {v} over the unconsumed kept classes. A literal is removed when its
  // vertex is not adjacent to v or to a chosen vertex, so each step walks the non-neighbours
  // (few in the dense graphs where this reasoning pays) instead of every class. On a conflict,
  // the classes of the unsatisfiable subset are consumed (dropped from kept_) and it returns
  // true. (Failed-literal detection on top, tried: under 1% fewer nodes, more time.)
  bool refuted_by_unit_propagation(std::size_t v, std::size_t t) {
    alive_ = kept_;
    std::copy(class_size_.begin(), class_size_.end(), live_.begin());
    units_.clear();
    std::size_t conflict = remove_non_neighbours(v, t, t);
    if (conflict == t) {
      // Classes that were singletons already are units too.
      for (const std::size_t i : singletons_) {
        if (!consumed_[i]) units_.push_back(i);
      }
      conflict = propagate_units(t);
    }
    if (conflict == t) return false;
    consume_conflict_subset(conflict, t);
    return true;
  }

  // Processes the unit queue until it is empty or a class empties; returns that class or t.
  std::size_t propagate_units(std::size_t t) {
    for (std::size_t head = 0; head < units_.size(); ++head) {
      const std::size_t j = units_[head];
      std::size_t u = 0;
      for (std::size_t k = class_start_[j]; k < class_start_[j + 1]; ++k) {
        const std::size_t member = members_[k];
        if ((alive_[member >> 6] >> (member & 63)) & 1) u = member;
      }
      // u is chosen: it leaves the live set (it is not its own neighbour), so class j, now
      // satisfied, has no live vertex left and no removal reaches it again. Every vertex still
      // live is adjacent to u.
      alive_[u >> 6] &= ~(std::uint64_t{1} << (u & 63));
      removed_by_[u] = kChosen;
      const std::size_t conflict = remove_non_neighbours(u, j, t);
      if (conflict != t) return conflict;
    }
    return t;
  }

  // Removes the live kept vertices not adjacent to `from`, whose choice `cause` (a class, or t
  // for the branching vertex itself) explains the removals and is recorded for each. Returns
  // the first class emptied, or t.
  std::size_t remove_non_neighbours(std::size_t from, std::size_t cause, std::size_t t) {
    // The hottest loop of the dense searches: raw pointers, so that the stores below are not
    // taken to alias the vectors' own pointers and reloaded each time.
    const std::uint64_t* row = adj(from);
    std::uint64_t* alive = alive_.data();
    const std::size_t* class_of = class_of_.data();
    std::size_t* live = live_.data();
    std::size_t* removed_by = removed_by_.data();
    for (std::size_t w = 0; w < words_; ++w) {
      std::uint64_t bits = alive[w] & ~row[w];
      alive[w] &= ~bits;
      for (; bits != 0; bits &= bits - 1) {
        const std::size_t u = 64 * w + static_cast<std::size_t>(std::countr_zero(bits));
        const std::size_t i = class_of[u];
        removed_by[u] = cause;
        if (--live[i] == 0) return i;
        if (live[i] == 1) units_.push_back(i);
      }
    }
    return t;
  }

  // Consumes the unsatisfiable subset of a conflict: the emptied class, the unit classes whose
  // choices removed its vertices, theirs in turn, and so on (read back from removed_by_, so
  // propagation itself records one number per removal). Every member of a class on this path
  // that is not live was removed or chosen in this propagation, so removed_by_ is current.
  void consume_conflict_subset(std::size_t conflict, std::size_t t) {
    std::fill_n(subset_.data(), subset_words_, 0);
    subset_[conflict >> 6] |= std::uint64_t{1} << (conflict & 63);
    units_.assign(1, conflict);  // reused as the path stack
    while (!units_.empty()) {
      const std::size_t i = units_.back();
      units_.pop_back();
      consumed_[i] = 1;
      for (std::size_t k = class_start_[i]; k < class_start_[i + 1]; ++k) {
        const std::size_t u = members_[k];
        kept_[u >> 6] &= ~(std::uint64_t{1} << (u & 63));
        if ((alive_[u >> 6] >> (u & 63)) & 1) continue;
        const std::size_t cause = removed_by_[u];
        if (cause >= t) continue;  // removed by v, or the class's chosen vertex
        std::uint64_t& word = subset_[cause >> 6];
        const std::uint64_t bit = std::uint64_t{1} << (cause & 63);
        if ((word & bit) == 0) {
          word |= bit;
          units_.push_back(cause);
        }
      }
    }
  }

  // The root branches like any node (by colour) or, in dense graphs, by position, last first
  // (Tomita's MCS numbering; PMC does the same): vertex i's subproblem is its neighbours at
  // earlier positions, in this degeneracy order at most its core number of them, and
  // earlier neighbours + 1 bounds every clique whose last vertex is i (see
  // kPositionRootMinDensity for the choice).
  void expand_root_by_position(std::vector<std::uint64_t>& p) {
    // prefix_bound[i]: bound of the cliques whose last vertex is at position <= i.
    std::vector<std::size_t> prefix_bound(m_, 0);
    for (std::size_t i = 0; i < m_; ++i) {
      std::size_t earlier = 0;
      const std::uint64_t* row = adj(i);
      for (std::size_t k = 0; k <= (i >> 6); ++k) {
        const std::uint64_t below =
            k < (i >> 6) ? ~std::uint64_t{0} : (std::uint64_t{1} << (i & 63)) - 1;
        earlier += static_cast<std::size_t>(std::popcount(row[k] & below));
      }
      prefix_bound[i] = std::max(i > 0 ? prefix_bound[i - 1] : 0, earlier + 1);
    }
    root_bound_ = m_ > 0 ? prefix_bound[m_ - 1] : 0;
    std::vector<std::uint64_t>& child = child_stack_[0];
    for (std::size_t i = m_; i-- > 0;) {
      root_bound_ = std::min(root_bound_, prefix_bound[i]);
      if (prefix_bound[i] <= best_size_) return;
      if (check_time()) return tighten_root_bound(p);
      const std::uint64_t* row = adj(i);
      std::size_t earlier = 0;  // later positions are already removed from p
      for (std::size_t k = 0; k < words_; ++k) {
        child[k] = p[k] & row[k];
        earlier += static_cast<std::size_t>(std::popcount(child[k]));
      }
      if (earlier + 1 > best_size_) {
        current_.assign(1, i);
        if (earlier == 0) {
          best_size_ = 1;
          best_local_ = current_;
        } else {
          expand(1, child);
        }
        current_.clear();
        if (stopped()) return tighten_root_bound(p);
      }
      p[i >> 6] &= ~(std::uint64_t{1} << (i & 63));
    }
  }

  // Stopped at a root position: every unseen clique lies in p (the positions not yet done,
  // the current one included), so a colouring of p bounds them too, usually far below the
  // positions' bound (C500.9: 433 by positions).
  void tighten_root_bound(const std::vector<std::uint64_t>& p) {
    if (!timed_out_) return;  // proven by an alternate-order search: no bound needed
    root_bound_ =
        std::min(root_bound_, colour(p, best_size_ + 1, order_stack_[0], colour_stack_[0]));
  }

  void expand(std::size_t depth, std::vector<std::uint64_t>& p) {
    if (check_time()) return;
    std::vector<std::size_t>& order = order_stack_[depth];
    std::vector<std::size_t>& colours = colour_stack_[depth];
    const std::size_t size_c = current_.size();
    const std::size_t kmin = best_size_ >= size_c ? best_size_ - size_c + 1 : 1;
    const std::size_t used = colour(p, kmin, order, colours);
    if (depth == 0) root_bound_ = used;
    // Pruned vertices stay in P (children may take them), so once the incumbent grows the
    // colour test must cover them too: the remaining P then spans colours up to this.
    std::size_t pruned_colour = 0;
    if (use_maxsat_ && !order.empty() && kmin > 1 && kmin - 1 <= kMaxSatMaxClasses) {
      pruned_colour = prune_by_unit_propagation(kmin - 1, order, colours);
    }
    for (std::size_t idx = order.size(); idx-- > 0;) {
      const std::size_t remaining_colour = std::max(colours[idx], pruned_colour);
      if (size_c + remaining_colour <= best_size_) return;
      if (depth == 0) root_bound_ = remaining_colour;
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
      if (stopped()) return;
      p[v >> 6] &= ~(std::uint64_t{1} << (v & 63));
    }
  }

  void improve_incumbent() {
    std::vector<std::size_t> start;
    for (const std::size_t i : best_local_) start.push_back(vertices_[i]);
    if (start.empty()) start = initial_;
    const std::vector<std::size_t> found =
        local_search_clique(graph_, start, local_search_budget_, *solve_clock_);
    if (found.size() <= best_size_) return;
    // A clique larger than the incumbent has only vertices of core number >= the incumbent,
    // all of them in this search.
    std::vector<std::size_t> mapped;
    for (const std::size_t v : found) {
      if (local_[v] == m_) return;
      mapped.push_back(local_[v]);
    }
    best_size_ = mapped.size();
    best_local_ = std::move(mapped);
  }

  // One alternate-order search (race_alternate_order): its vertices (the same as this search's,
  // in the other queue's order, computed at the first run), its budget and its result.
  void run_alternate_order() {
    std::uint64_t budget = next_alternate_at_ / kAlternateShare;
    next_alternate_at_ *= 2;
    if (node_limit_ > 0) budget = std::min(budget, node_limit_ - std::min(node_limit_, nodes()));
    double time_left = 0.0;
    if (time_limit_s_ > 0.0) {
      time_left = time_limit_s_ - clock_.seconds();
      if (time_left <= 0.0) return;  // this search stops at its next clock reading
    }
    if (budget == 0) return;
    if (alternate_vertices_.empty()) {
      const Degeneracy other = compute_degeneracy(graph_, alternate_queue_);
      for (auto it = other.removal_order.rbegin(); it != other.removal_order.rend(); ++it) {
        if (local_[*it] < m_) alternate_vertices_.push_back(*it);
      }
    }
    BranchAndBound other(graph_, alternate_vertices_, best_size_, max_clique_size_, time_left,
                         budget);
    other.run();
    alternate_nodes_ += other.nodes();
    if (!other.best_local().empty()) {
      best_local_.clear();
      for (const std::size_t i : other.best_local()) {
        best_local_.push_back(local_[alternate_vertices_[i]]);
      }
      best_size_ = best_local_.size();
    }
    if (other.timed_out()) {
      alternate_bound_ = std::min(alternate_bound_, other.root_bound());
    } else {
      proven_by_alternate_ = true;
    }
  }

  const ConsistencyGraph& graph_;
  std::vector<std::size_t> vertices_;  // graph vertex of each local index
  std::vector<std::size_t> local_;     // local index of each graph vertex (m_ if not here)
  std::size_t m_;
  std::size_t words_;
  std::vector<std::uint64_t> adjacency_;
  std::size_t best_size_;
  std::size_t max_clique_size_;
  std::vector<std::size_t> best_local_;
  std::vector<std::size_t> current_;
  std::vector<std::vector<std::size_t>> order_stack_, colour_stack_;
  std::vector<std::vector<std::uint64_t>> child_stack_;
  std::vector<std::uint64_t> uncoloured_, klass_, classes_;
  // Unit-propagation scratch: the unconsumed kept vertices and those still live in one
  // propagation; per kept vertex its class and the class whose choice removed it; per class its
  // members (members_ from class_start_[i]), live count and whether it is consumed; the unit
  // queue and the conflict's subset.
  std::vector<std::uint64_t> kept_, alive_, subset_;
  std::vector<std::size_t> class_of_, removed_by_, class_start_, class_size_, singletons_, members_,
      live_, units_;
  std::vector<unsigned char> consumed_;
  std::size_t subset_words_ = 0;
  bool use_maxsat_ = false;
  std::uint64_t improve_at_ = 0;  // node count at which the local search runs (0 = never)
  std::vector<std::size_t> initial_;
  LocalSearchBudget local_search_budget_;
  const Stopwatch* solve_clock_ = nullptr;
  bool position_root_ = false;
  double time_limit_s_;
  std::uint64_t node_limit_;
  Stopwatch clock_;
  Deadline deadline_{clock_, time_limit_s_};
  bool timed_out_ = false;
  std::size_t root_bound_ = std::numeric_limits<std::size_t>::max();
  std::uint64_t nodes_ = 0;
  // Alternate-order searches (race_alternate_order; next_alternate_at_ = 0: none).
  std::uint64_t next_alternate_at_ = 0;
  DegeneracyQueue alternate_queue_ = DegeneracyQueue::kAuto;
  std::vector<std::size_t> alternate_vertices_;
  std::uint64_t alternate_nodes_ = 0;
  std::size_t alternate_bound_ = std::numeric_limits<std::size_t>::max();
  bool proven_by_alternate_ = false;
};

// Nodes the colouring search takes before the local search is asked for a better incumbent.
// Registration graphs are proven in at most a few thousand nodes (N = 5000 at 50% outliers: about
// 5000), so the local search never delays them; DIMACS instances that take longer are where a weak
// incumbent costs most (gen400_p0.9_75: greedy finds 47 of 75).
constexpr std::uint64_t kProbeNodes = 20000;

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

  // The colouring search from the greedy incumbent in result.vertices, over the vertices whose
  // core number admits a larger clique, densest first (reverse removal order). After
  // kProbeNodes the local search may raise its incumbent.
  static void search_by_colouring(const ConsistencyGraph& graph, const Degeneracy& degeneracy,
                                  const CliqueOptions& options, const Stopwatch& clock,
                                  CliqueResult& result) {
    const std::size_t lower = result.vertices.size();
    std::vector<std::size_t> candidates;
    for (auto it = degeneracy.removal_order.rbegin(); it != degeneracy.removal_order.rend(); ++it) {
      if (degeneracy.core_number[*it] >= lower) candidates.push_back(*it);
    }
    const std::size_t core_bound = degeneracy.max_core + 1;
    const double remaining_time =
        options.time_limit_s > 0.0 ? std::max(1e-9, options.time_limit_s - clock.seconds()) : 0.0;
    BranchAndBound search(graph, candidates, lower, core_bound, remaining_time, options.node_limit);
    const std::uint64_t n = graph.num_vertices();
    LocalSearchBudget budget;
    budget.max_work = incumbent_search_work(n);
    budget.deadline_s = options.time_limit_s;
    search.improve_incumbent_after(kProbeNodes, result.vertices, budget, clock);
    search.race_alternate_order(kProbeNodes, DegeneracyQueue::kByComplementDegree);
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
  }

  void run(const ConsistencyGraph& graph, const CliqueOptions& options, const Stopwatch& clock,
           CliqueResult& result) const override {
    const Degeneracy degeneracy = compute_degeneracy(graph);
    result.vertices = start_clique(
        greedy_max_clique(graph, degeneracy, kGreedyRestarts, options.initial_clique.size()),
        options);
    const std::size_t core_bound = graph.num_vertices() == 0 ? 0 : degeneracy.max_core + 1;
    result.upper_bound = core_bound;
    if (result.vertices.size() >= core_bound) {
      result.upper_bound = result.vertices.size();
      result.proven_optimal = true;
      return;
    }
    // A clique larger than the incumbent lies among the vertices of core number >= its size.
    // Those are often near-complete where the whole graph is not (registration graphs: the
    // inliers' clique and few outliers survive; N = 5000 at 50% outliers, density 0.28 overall,
    // keeps about 2500 vertices at complement degree ~1), so the plan is made for them alone.
    std::vector<std::size_t> candidates;
    for (std::size_t v = 0; v < graph.num_vertices(); ++v) {
      if (degeneracy.core_number[v] >= result.vertices.size()) candidates.push_back(v);
    }
    const ComplementPlan plan = method_ == ExactMethod::kComplement ? ComplementPlan::kSearch
                                : method_ == ExactMethod::kColouring
                                    ? ComplementPlan::kSkip
                                    : plan_complement_search(graph, candidates);
    if (plan != ComplementPlan::kSkip) {
      CliqueOptions probe = options;
      if (plan == ComplementPlan::kProbe) {
        probe.node_limit = options.node_limit > 0
                               ? std::min(options.node_limit, kComplementProbeNodes)
                               : kComplementProbeNodes;
      }
      const ComplementSearchResult search =
          max_clique_by_complement(graph, candidates, result.vertices.size(), probe, clock);
      if (!search.clique.empty()) result.vertices = search.clique;
      result.nodes_explored = search.nodes;
      result.upper_bound = std::min(core_bound, search.upper_bound);
      // A probe stopped by its own budget hands over to colouring (with its clique as the
      // incumbent); stopped by the caller's limits, or finished, it is the answer.
      const bool caller_limit =
          (options.node_limit > 0 && search.nodes >= options.node_limit) ||
          (options.time_limit_s > 0.0 && clock.seconds() >= options.time_limit_s);
      if (!search.timed_out || plan == ComplementPlan::kSearch || caller_limit) {
        if (search.timed_out) result.status = budget_status(options, search.nodes);
        result.proven_optimal = result.upper_bound == result.vertices.size();
        return;
      }
    }
    // After a probe: its nodes count against the caller's budget, its bound stays valid.
    const std::uint64_t probe_nodes = result.nodes_explored;
    const std::size_t probe_bound = result.upper_bound;
    CliqueOptions rest = options;
    if (rest.node_limit > 0) rest.node_limit -= probe_nodes;
    // The colouring search's own order is always the degree queue's (see kAlternateShare); on a
    // near-complete graph, ordered over its complement so far, that costs O(E) once more, as
    // much as the search's adjacency rows.
    if (default_degeneracy_queue(graph) == DegeneracyQueue::kByDegree) {
      search_by_colouring(graph, degeneracy, rest, clock, result);
    } else {
      search_by_colouring(graph, compute_degeneracy(graph, DegeneracyQueue::kByDegree), rest, clock,
                          result);
    }
    result.nodes_explored += probe_nodes;
    result.upper_bound =
        std::max(result.vertices.size(), std::min(result.upper_bound, probe_bound));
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
