#include "concord/io/g2o.h"

#include <Eigen/Cholesky>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>

namespace concord::io {
namespace {

Eigen::Isometry3d planar(double x, double y, double theta) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(x, y, 0.0);
  return t;
}

Eigen::Isometry3d from_rpy(const double* v) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(v[5], Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(v[4], Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(v[3], Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return t;
}

Eigen::Isometry3d from_quaternion(const double* v, bool* ok) {
  Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);  // w, x, y, z
  *ok = q.norm() > 1e-9;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (*ok) t.linear() = q.normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return t;
}

// Symmetric matrix from `count` upper-triangular row-major entries.
template <int N>
Eigen::Matrix<double, N, N> upper_triangular(const double* v) {
  Eigen::Matrix<double, N, N> m;
  int k = 0;
  for (int r = 0; r < N; ++r) {
    for (int c = r; c < N; ++c) {
      m(r, c) = v[k];
      m(c, r) = v[k];
      ++k;
    }
  }
  return m;
}

template <int N>
bool positive_definite(const Eigen::Matrix<double, N, N>& m) {
  return m.allFinite() && Eigen::LLT<Eigen::Matrix<double, N, N>>(m).info() == Eigen::Success;
}

// A 2D (x, y, yaw) information matrix in the 6x6 internal layout.
Matrix6d embed_planar(const Eigen::Matrix3d& info) {
  Matrix6d out = Matrix6d::Zero();
  const int idx[3] = {0, 1, 5};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out(idx[r], idx[c]) = info(r, c);
  }
  return out;
}

// g2o's SE3 error uses the quaternion vector part (half the rotation vector to first order).
Matrix6d from_quaternion_information(const Matrix6d& g2o) {
  Eigen::Matrix<double, 6, 1> j;
  j << 1, 1, 1, 0.5, 0.5, 0.5;
  return j.asDiagonal() * g2o * j.asDiagonal();
}

struct Counter {
  std::size_t toro_g2o_order = 0, missing_information = 0;
  std::map<std::string, std::size_t> skipped;
};

}  // namespace

std::vector<int> active_dimensions(int dimension) {
  if (dimension == 2) return {0, 1, 5};
  return {0, 1, 2, 3, 4, 5};
}

Result<PoseGraphData> read_pose_graph(const std::string& path,
                                      const PoseGraphReadOptions& options) {
  std::ifstream in(path);
  if (!in) return io_error(path + ": cannot open");
  PoseGraphData graph;
  Counter counter;
  bool seen_2d = false, seen_3d = false;
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string tag;
    if (!(words >> tag) || tag[0] == '#') continue;
    const std::string where = path + ": line " + std::to_string(line_no);
    std::vector<double> v;
    std::vector<std::string> tokens;  // as written: ids are read from them exactly
    std::string token;
    while (words >> token) {
      tokens.push_back(token);
      char* end = nullptr;
      const double x = std::strtod(token.c_str(), &end);
      if (end == token.c_str() || *end != '\0') {
        return invalid_input(where + ": '" + token + "' is not a number");
      }
      if (!std::isfinite(x)) return invalid_input(where + ": '" + token + "' is not finite");
      v.push_back(x);
    }
    auto need = [&](std::size_t lo, std::size_t hi) -> Status {
      if (v.size() < lo || v.size() > hi) {
        return invalid_input(where + ": " + tag + " needs " + std::to_string(lo) +
                             (hi != lo ? " or " + std::to_string(hi) : std::string()) +
                             " numbers, got " + std::to_string(v.size()));
      }
      return ok_status();
    };
    // Ids as 64-bit integers, exactly: multi-robot graphs key poses by GTSAM symbols, a robot's
    // letter in the top byte ('a' << 56 = 6989586621679009792), beyond a double's 2^53. An id
    // written as a number with a fraction or exponent ("3.0", "1e3") must be a whole number.
    auto integer_id = [&](std::size_t k, long long* id) -> Status {
      const std::string& t = tokens[k];
      const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), *id);
      if (ec == std::errc() && end == t.data() + t.size()) return ok_status();
      if (ec == std::errc::result_out_of_range) {
        return invalid_input(where + ": id '" + t + "' is beyond 64-bit integers");
      }
      const double x = v[k];
      if (x != std::floor(x) || std::abs(x) > 9.0e15) {
        return invalid_input(where + ": id '" + t + "' is not an integer");
      }
      *id = static_cast<long long>(x);
      return ok_status();
    };
    if (tag == "FIX") {  // g2o's fixed vertices: ids held during optimisation
      if (v.empty()) return invalid_input(where + ": FIX needs at least one vertex id");
      for (std::size_t k = 0; k < v.size(); ++k) {
        long long fixed_id = 0;
        if (Status t = integer_id(k, &fixed_id); !t.ok()) return t;
        graph.fixed.push_back({fixed_id, line_no});
      }
      continue;
    }
    const bool is_2d_tag =
        tag == "VERTEX_SE2" || tag == "EDGE_SE2" || tag == "VERTEX2" || tag == "EDGE2";
    const bool is_3d_tag =
        tag == "VERTEX_SE3:QUAT" || tag == "EDGE_SE3:QUAT" || tag == "VERTEX3" || tag == "EDGE3";
    if (!is_2d_tag && !is_3d_tag) {
      ++counter.skipped[tag];
      ++graph.skipped_lines;
      continue;
    }
    seen_2d |= is_2d_tag;
    seen_3d |= is_3d_tag;
    if (seen_2d && seen_3d) return invalid_input(where + ": mixes 2D and 3D tags");
    long long id = 0;
    if (tag.rfind("VERTEX", 0) == 0) {
      Status s = is_2d_tag ? need(4, 4) : (tag == "VERTEX3" ? need(7, 7) : need(8, 8));
      if (!s.ok()) return s;
      if (Status t = integer_id(0, &id); !t.ok()) return t;
      if (graph.vertices.count(id))
        return invalid_input(where + ": vertex " + std::to_string(id) + " defined twice");
      Eigen::Isometry3d pose;
      if (is_2d_tag) {
        pose = planar(v[1], v[2], v[3]);
      } else if (tag == "VERTEX3") {
        pose = from_rpy(v.data() + 1);
      } else {
        bool ok = false;
        pose = from_quaternion(v.data() + 1, &ok);
        if (!ok) return invalid_input(where + ": zero quaternion");
      }
      graph.vertices[id] = pose;
      continue;
    }
    // Edges.
    PoseGraphEdge edge;
    edge.line = line_no;
    Status s = tag == "EDGE_SE2" || tag == "EDGE2" ? need(11, 11)
               : tag == "EDGE3"                    ? need(8, 29)
                                                   : need(30, 30);
    if (!s.ok()) return s;
    if (tag == "EDGE3" && v.size() != 8 && v.size() != 29) return need(29, 29);
    if (Status t = integer_id(0, &edge.from); !t.ok()) return t;
    if (Status t = integer_id(1, &edge.to); !t.ok()) return t;
    if (edge.from == edge.to) return invalid_input(where + ": edge from a vertex to itself");
    const double* m = v.data() + 2;
    if (is_2d_tag) {
      edge.measurement = planar(m[0], m[1], m[2]);
      const double* w = m + 3;
      Eigen::Matrix3d info;
      if (tag == "EDGE_SE2") {
        info = upper_triangular<3>(w);
      } else {
        // TORO order: xx xy yy tt xt yt.
        info << w[0], w[1], w[4], w[1], w[2], w[5], w[4], w[5], w[3];
        const Eigen::Matrix3d g2o_order = upper_triangular<3>(w);
        if (!positive_definite<3>(info) && positive_definite<3>(g2o_order)) {
          info = g2o_order;
          ++counter.toro_g2o_order;
        }
      }
      if (options.information_is_sqrt) info = (info.transpose() * info).eval();
      if (!positive_definite<3>(info)) {
        return invalid_input(where + ": information matrix is not positive definite");
      }
      edge.information = embed_planar(info);
    } else if (tag == "EDGE3") {
      edge.measurement = from_rpy(m);
      if (v.size() == 8) {
        ++counter.missing_information;
        edge.information = Matrix6d::Identity();
      } else {
        edge.information = upper_triangular<6>(m + 6);
        if (options.information_is_sqrt)
          edge.information = (edge.information.transpose() * edge.information).eval();
      }
      if (!positive_definite<6>(edge.information)) {
        return invalid_input(where + ": information matrix is not positive definite");
      }
    } else {
      bool ok = false;
      edge.measurement = from_quaternion(m, &ok);
      if (!ok) return invalid_input(where + ": zero quaternion");
      Matrix6d info = upper_triangular<6>(m + 7);
      if (options.information_is_sqrt) info = (info.transpose() * info).eval();
      if (!positive_definite<6>(info)) {
        return invalid_input(where + ": information matrix is not positive definite");
      }
      edge.information = from_quaternion_information(info);
    }
    graph.edges.push_back(edge);
  }
  if (!seen_2d && !seen_3d) return invalid_input(path + ": no pose vertices or edges");
  graph.dimension = seen_2d ? 2 : 3;
  if (!graph.vertices.empty()) {
    for (const PoseGraphEdge& e : graph.edges) {
      for (const long long id : {e.from, e.to}) {
        if (!graph.vertices.count(id)) {
          return invalid_input(path + ": line " + std::to_string(e.line) + ": edge uses vertex " +
                               std::to_string(id) + ", which has no VERTEX line");
        }
      }
    }
  }
  std::set<long long> edge_ends;  // for FIX lines of edge-only files
  if (!graph.fixed.empty() && graph.vertices.empty()) {
    for (const PoseGraphEdge& e : graph.edges) edge_ends.insert({e.from, e.to});
  }
  for (const auto& [id, line] : graph.fixed) {
    if (graph.vertices.count(id) == 0 && edge_ends.count(id) == 0) {
      return invalid_input(path + ": line " + std::to_string(line) + ": FIX names vertex " +
                           std::to_string(id) + ", which the graph does not have");
    }
  }
  if (counter.toro_g2o_order) {
    graph.warnings.push_back(std::to_string(counter.toro_g2o_order) +
                             " EDGE2 information blocks are not positive definite in TORO order "
                             "but are in g2o order; read in g2o order");
  }
  if (counter.missing_information) {
    graph.warnings.push_back(std::to_string(counter.missing_information) +
                             " EDGE3 lines without information: identity used");
  }
  for (const auto& [tag, count] : counter.skipped) {
    graph.warnings.push_back("skipped " + std::to_string(count) + " '" + tag +
                             "' lines (not pose vertices or edges)");
  }
  return graph;
}

Status write_g2o(const PoseGraphData& graph, const std::string& path) {
  std::ofstream out(path);
  if (!out) return io_error(path + ": cannot open for writing");
  out << std::setprecision(std::numeric_limits<double>::max_digits10);
  const bool planar_graph = graph.dimension == 2;
  for (const auto& [id, pose] : graph.vertices) {
    const Eigen::Vector3d t = pose.translation();
    if (planar_graph) {
      out << "VERTEX_SE2 " << id << ' ' << t.x() << ' ' << t.y() << ' '
          << std::atan2(pose.linear()(1, 0), pose.linear()(0, 0)) << '\n';
    } else {
      const Eigen::Quaterniond q(pose.linear());
      out << "VERTEX_SE3:QUAT " << id << ' ' << t.x() << ' ' << t.y() << ' ' << t.z() << ' '
          << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w() << '\n';
    }
  }
  for (const auto& [id, line] : graph.fixed) out << "FIX " << id << '\n';
  for (const PoseGraphEdge& e : graph.edges) {
    const Eigen::Vector3d t = e.measurement.translation();
    if (planar_graph) {
      out << "EDGE_SE2 " << e.from << ' ' << e.to << ' ' << t.x() << ' ' << t.y() << ' '
          << std::atan2(e.measurement.linear()(1, 0), e.measurement.linear()(0, 0));
      const int idx[3] = {0, 1, 5};
      for (int r = 0; r < 3; ++r) {
        for (int c = r; c < 3; ++c) out << ' ' << e.information(idx[r], idx[c]);
      }
    } else {
      const Eigen::Quaterniond q(e.measurement.linear());
      out << "EDGE_SE3:QUAT " << e.from << ' ' << e.to << ' ' << t.x() << ' ' << t.y() << ' '
          << t.z() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w();
      Eigen::Matrix<double, 6, 1> j;
      j << 1, 1, 1, 2, 2, 2;  // back to g2o's quaternion-vector convention
      const Matrix6d info = j.asDiagonal() * e.information * j.asDiagonal();
      for (int r = 0; r < 6; ++r) {
        for (int c = r; c < 6; ++c) out << ' ' << info(r, c);
      }
    }
    out << '\n';
  }
  if (!out) return io_error(path + ": write failed");
  return ok_status();
}

}  // namespace concord::io
