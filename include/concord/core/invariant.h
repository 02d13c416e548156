// PairwiseInvariant: decides whether two correspondences are mutually consistent.
//
// An invariant is a quantity a correct pair of matches preserves under the unknown motion (the
// distance between two points under a rigid motion, a loop's composed error in a pose graph).
// Every invariant reports a non-negative discrepancy score(i, j) and a threshold; the pair is
// consistent iff score <= threshold. ConsistencyGraph joins consistent pairs by an edge.
//
// A new invariant is one small class: implement size(), name(), score() and threshold(); for
// speed, override test_row() with a loop the compiler can vectorise.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace concord {

class PairwiseInvariant {
 public:
  virtual ~PairwiseInvariant() = default;

  // Number of correspondences (graph vertices).
  virtual std::size_t size() const = 0;
  // Short stable name ("euclidean", "mahalanobis", ...).
  virtual std::string name() const = 0;
  // Non-negative discrepancy of the pair (i, j), symmetric in i and j; +inf when undefined.
  virtual double score(std::size_t i, std::size_t j) const = 0;
  // The pair is consistent iff score(i, j) <= threshold().
  virtual double threshold() const = 0;

  bool consistent(std::size_t i, std::size_t j) const { return score(i, j) <= threshold(); }

  // Writes consistent(i, j) as 0/1 into out[j - begin] for every j in [begin, end).
  // Must agree exactly with consistent(); the default loops over it.
  virtual void test_row(std::size_t i, std::size_t begin, std::size_t end,
                        std::uint8_t* out) const;
};

}  // namespace concord
