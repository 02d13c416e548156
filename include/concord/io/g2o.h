// Pose graphs in g2o and TORO syntax, 2D or 3D, detected from the tags (DESIGN.md §6).
//
//   g2o   VERTEX_SE2 id x y theta             EDGE_SE2 i j dx dy dtheta I11 I12 I13 I22 I23 I33
//         VERTEX_SE3:QUAT id x y z qx qy qz qw
//         EDGE_SE3:QUAT i j x y z qx qy qz qw + 21 upper-triangular information entries over
//         (t, quaternion vector part)
//   TORO  VERTEX2 id x y theta                EDGE2 i j dx dy dtheta + 6 information values in
//         TORO order I_xx I_xy I_yy I_tt I_xt I_yt
//         VERTEX3 id x y z roll pitch yaw     EDGE3 i j x y z roll pitch yaw [+ 21 entries]
//
// One internal convention: poses are Isometry3d (2D: z = 0, rotation about z), an edge's
// measurement is T_i^-1 T_j, and its information is 6x6 over [translation, rotation vector]
// (2D graphs use the x, y, yaw rows and columns 0, 1, 5). The g2o SE3 quaternion-vector block is
// converted (the vector part is half the rotation vector to first order); TORO 3D's roll/pitch/yaw
// block is taken as the rotation vector (equal to first order). File quirks handled, each with a
// warning in the result: TORO 2D information that is not positive definite in TORO order but is in
// g2o order (w20000.txt) is read in g2o order; EDGE3 without information gets the identity; tags
// that are not poses or pose edges (EQUIV, BR landmarks, VERTEX_TRACKXYZ, ...) are skipped
// and counted; FIX lines (vertices the optimiser holds) are kept. Malformed numbers, wrong field
// counts, non-finite values, non-positive-definite information and unknown vertex ids in edges are
// errors naming the file and line.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "concord/core/result.h"

namespace concord::io {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct PoseGraphEdge {
  long long from = 0, to = 0;
  Eigen::Isometry3d measurement = Eigen::Isometry3d::Identity();  // T_from^-1 T_to
  Matrix6d information = Matrix6d::Identity();
  std::size_t line = 0;  // source line (0 when built in code)
};

struct PoseGraphData {
  int dimension = 3;                                // 2 or 3
  std::map<long long, Eigen::Isometry3d> vertices;  // may be empty (edge-only files)
  std::vector<PoseGraphEdge> edges;
  // FIX lines: vertices held at their initial values during optimisation (id, source line).
  std::vector<std::pair<long long, std::size_t>> fixed;
  std::vector<std::string> warnings;  // quirks handled while reading (one per kind, with counts)
  std::size_t skipped_lines = 0;
};

struct PoseGraphReadOptions {
  // Some benchmark files store the square-root information (1/sigma, not 1/sigma^2): sphere2500
  // has 10 / 100 / 25 on its diagonal, while its ground-truth file shows sigma = 0.1 m, 0.01 rad,
  // 0.04 rad. With this set, each file matrix A is read as the information A^T A.
  bool information_is_sqrt = false;
};

Result<PoseGraphData> read_pose_graph(const std::string& path,
                                      const PoseGraphReadOptions& options = {});

// g2o syntax (VERTEX_SE2/EDGE_SE2 or VERTEX_SE3:QUAT/EDGE_SE3:QUAT), full precision.
Status write_g2o(const PoseGraphData& graph, const std::string& path);

// The indices of the information matrix a graph of this dimension uses: {0, 1, 5} or 0..5.
std::vector<int> active_dimensions(int dimension);

}  // namespace concord::io
