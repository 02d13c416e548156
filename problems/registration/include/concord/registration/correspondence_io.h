// File formats of correspondence registration.
//
// Correspondence file (`concord match --correspondences`): one correspondence per line, numbers
// separated by spaces, tabs or commas; blank lines and lines starting with '#' are skipped.
//   6 numbers    xs ys zs xt yt zt
//   8 numbers    ... sigma_s sigma_t            isotropic standard deviations (source, target)
//   24 numbers   ... Sigma_s (9) Sigma_t (9)    full 3x3 covariances, row-major
// Every row must have the same count. Errors name the file and line.
//
// Row-matched point files: row i of the source file corresponds to row i of the target file;
// PLY (ascii / binary_little_endian), PCD, or text with x y z per line (same separators as above).
//
// Ground truth (`--gt`): a 3x4 or 4x4 matrix, row-major, whose top-left block is s R (so a rigid
// transform is a plain T_target_source); s = cbrt(det) and R = block / s.
//
// TEASER++ benchmark folder: src.ply, dst.ply, parameters.txt ("Noise Bound: b"), R_ref.csv,
// t_ref.csv, s_ref.csv, as in TEASER++'s test/benchmark/data/benchmark_N.
#pragma once

#include <string>

#include "concord/core/correspondence.h"
#include "concord/core/result.h"
#include "concord/geometry/umeyama.h"

namespace concord::registration {

Result<CorrespondenceSet> read_correspondences(const std::string& path);
Status write_correspondences(const CorrespondenceSet& set, const std::string& path);

Result<CorrespondenceSet> read_point_pairs(const std::string& source_path,
                                           const std::string& target_path);

Result<geometry::Similarity> read_similarity(const std::string& path);

struct TeaserBenchmark {
  CorrespondenceSet set;
  geometry::Similarity ground_truth;
  double noise_bound = 0.0;
};
Result<TeaserBenchmark> read_teaser_benchmark(const std::string& folder);

}  // namespace concord::registration
