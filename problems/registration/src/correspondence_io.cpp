#include "concord/registration/correspondence_io.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <vector>

#include "concord/io/pcd.h"
#include "concord/io/ply.h"

namespace concord::registration {
namespace {

// The numbers of one text line (separators: space, tab, comma). Fails naming the bad token.
Result<std::vector<double>> parse_numbers(const std::string& line, const std::string& where) {
  std::vector<double> values;
  std::size_t pos = 0;
  while (pos < line.size()) {
    while (pos < line.size() &&
           (line[pos] == ' ' || line[pos] == '\t' || line[pos] == ',' || line[pos] == '\r')) {
      ++pos;
    }
    if (pos >= line.size()) break;
    std::size_t end = pos;
    while (end < line.size() && line[end] != ' ' && line[end] != '\t' && line[end] != ',' &&
           line[end] != '\r') {
      ++end;
    }
    const std::string token = line.substr(pos, end - pos);
    char* stop = nullptr;
    const double v = std::strtod(token.c_str(), &stop);
    if (stop == token.c_str() || *stop != '\0') {
      return invalid_input(where + ": '" + token + "' is not a number");
    }
    if (!std::isfinite(v)) return invalid_input(where + ": '" + token + "' is not finite");
    values.push_back(v);
    pos = end;
  }
  return values;
}

bool skipped(const std::string& line) {
  const std::size_t first = line.find_first_not_of(" \t\r");
  return first == std::string::npos || line[first] == '#';
}

// All numeric rows of a text file, each with the line number it came from.
struct Rows {
  std::vector<std::vector<double>> values;
  std::vector<std::size_t> line_numbers;
};
Result<Rows> read_rows(const std::string& path) {
  std::ifstream in(path);
  if (!in) return io_error(path + ": cannot open");
  Rows rows;
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (skipped(line)) continue;
    Result<std::vector<double>> values =
        parse_numbers(line, path + ": line " + std::to_string(line_no));
    if (!values.ok()) return values.status();
    rows.values.push_back(std::move(*values));
    rows.line_numbers.push_back(line_no);
  }
  return rows;
}

bool has_suffix(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

Result<std::vector<Eigen::Vector3d>> read_points(const std::string& path) {
  if (has_suffix(path, ".ply")) return io::read_ply_vertices(path);
  if (has_suffix(path, ".pcd")) {
    Result<PointCloud> cloud = io::read_pcd(path);
    if (!cloud.ok()) return cloud.status();
    return cloud->points;
  }
  Result<Rows> rows = read_rows(path);
  if (!rows.ok()) return rows.status();
  std::vector<Eigen::Vector3d> points;
  for (std::size_t r = 0; r < rows->values.size(); ++r) {
    if (rows->values[r].size() != 3) {
      return invalid_input(path + ": line " + std::to_string(rows->line_numbers[r]) +
                           ": expected 3 numbers (x y z), got " +
                           std::to_string(rows->values[r].size()));
    }
    points.emplace_back(rows->values[r][0], rows->values[r][1], rows->values[r][2]);
  }
  return points;
}

// A whole file of numbers, flattened (for the small matrix files).
Result<std::vector<double>> read_all_numbers(const std::string& path) {
  Result<Rows> rows = read_rows(path);
  if (!rows.ok()) return rows.status();
  std::vector<double> all;
  for (const std::vector<double>& row : rows->values) all.insert(all.end(), row.begin(), row.end());
  return all;
}

Status check_covariance(const Eigen::Matrix3d& c, const std::string& where) {
  if ((c - c.transpose()).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + c.cwiseAbs().maxCoeff())) {
    return invalid_input(where + ": covariance is not symmetric");
  }
  const Eigen::Vector3d eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(c).eigenvalues();
  if (eig.minCoeff() < -1e-12 * (1.0 + eig.cwiseAbs().maxCoeff())) {
    return invalid_input(where + ": covariance is not positive semi-definite");
  }
  return ok_status();
}

}  // namespace

Result<CorrespondenceSet> read_correspondences(const std::string& path) {
  Result<Rows> rows = read_rows(path);
  if (!rows.ok()) return rows.status();
  if (rows->values.empty()) return invalid_input(path + ": no correspondences");
  const std::size_t columns = rows->values.front().size();
  if (columns != 6 && columns != 8 && columns != 24) {
    return invalid_input(path + ": line " + std::to_string(rows->line_numbers.front()) + ": " +
                         std::to_string(columns) +
                         " numbers; expected 6 (xs ys zs xt yt zt), 8 (+ sigma_s sigma_t) or "
                         "24 (+ two row-major 3x3 covariances)");
  }
  CorrespondenceSet set;
  for (std::size_t r = 0; r < rows->values.size(); ++r) {
    const std::vector<double>& v = rows->values[r];
    const std::string where = path + ": line " + std::to_string(rows->line_numbers[r]);
    if (v.size() != columns) {
      return invalid_input(where + ": " + std::to_string(v.size()) + " numbers, but line " +
                           std::to_string(rows->line_numbers.front()) + " has " +
                           std::to_string(columns));
    }
    const Eigen::Vector3d p(v[0], v[1], v[2]), q(v[3], v[4], v[5]);
    if (columns == 6) {
      set.add(p, q);
      continue;
    }
    Eigen::Matrix3d cs, ct;
    if (columns == 8) {
      if (v[6] < 0.0 || v[7] < 0.0) return invalid_input(where + ": negative standard deviation");
      cs = v[6] * v[6] * Eigen::Matrix3d::Identity();
      ct = v[7] * v[7] * Eigen::Matrix3d::Identity();
    } else {
      cs = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(v.data() + 6);
      ct = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(v.data() + 15);
      if (Status s = check_covariance(cs, where + " (source)"); !s.ok()) return s;
      if (Status s = check_covariance(ct, where + " (target)"); !s.ok()) return s;
    }
    set.add(p, q, cs, ct);
  }
  return set;
}

Status write_correspondences(const CorrespondenceSet& set, const std::string& path) {
  std::ofstream out(path);
  if (!out) return io_error(path + ": cannot open for writing");
  out << std::setprecision(std::numeric_limits<double>::max_digits10);
  out << "# xs ys zs xt yt zt" << (set.has_covariances() ? " Sigma_s(9) Sigma_t(9)" : "") << '\n';
  for (std::size_t i = 0; i < set.size(); ++i) {
    out << set.source[i].x() << ' ' << set.source[i].y() << ' ' << set.source[i].z() << ' '
        << set.target[i].x() << ' ' << set.target[i].y() << ' ' << set.target[i].z();
    if (set.has_covariances()) {
      for (const Eigen::Matrix3d* c : {&set.source_covariance[i], &set.target_covariance[i]}) {
        for (int r = 0; r < 3; ++r) {
          for (int k = 0; k < 3; ++k) out << ' ' << (*c)(r, k);
        }
      }
    }
    out << '\n';
  }
  if (!out) return io_error(path + ": write failed");
  return ok_status();
}

Result<CorrespondenceSet> read_point_pairs(const std::string& source_path,
                                           const std::string& target_path) {
  Result<std::vector<Eigen::Vector3d>> source = read_points(source_path);
  if (!source.ok()) return source.status();
  Result<std::vector<Eigen::Vector3d>> target = read_points(target_path);
  if (!target.ok()) return target.status();
  if (source->size() != target->size()) {
    return invalid_input(source_path + " has " + std::to_string(source->size()) + " points but " +
                         target_path + " has " + std::to_string(target->size()) +
                         " (row-matched files need equal counts)");
  }
  CorrespondenceSet set;
  for (std::size_t i = 0; i < source->size(); ++i) set.add((*source)[i], (*target)[i]);
  return set;
}

Result<geometry::Similarity> read_similarity(const std::string& path) {
  Result<std::vector<double>> v = read_all_numbers(path);
  if (!v.ok()) return v.status();
  if (v->size() != 12 && v->size() != 16) {
    return invalid_input(path + ": " + std::to_string(v->size()) +
                         " numbers; expected a 3x4 or 4x4 row-major matrix (12 or 16)");
  }
  const Eigen::Map<const Eigen::Matrix<double, 3, 4, Eigen::RowMajor>> m(v->data());
  const Eigen::Matrix3d sR = m.leftCols<3>();
  const double det = sR.determinant();
  if (!(det > 0.0)) return invalid_input(path + ": the 3x3 block has determinant <= 0");
  geometry::Similarity out;
  out.scale = std::cbrt(det);
  out.rotation = sR / out.scale;
  out.translation = m.col(3);
  if ((out.rotation.transpose() * out.rotation - Eigen::Matrix3d::Identity()).norm() > 1e-4) {
    return invalid_input(path + ": the 3x3 block is not a scaled rotation");
  }
  return out;
}

Result<TeaserBenchmark> read_teaser_benchmark(const std::string& folder) {
  TeaserBenchmark out;
  Result<CorrespondenceSet> set = read_point_pairs(folder + "/src.ply", folder + "/dst.ply");
  if (!set.ok()) return set.status();
  out.set = std::move(*set);
  std::ifstream params(folder + "/parameters.txt");
  if (!params) return io_error(folder + "/parameters.txt: cannot open");
  std::string line;
  bool found = false;
  while (std::getline(params, line)) {
    const std::string key = "Noise Bound:";
    if (line.rfind(key, 0) == 0) {
      out.noise_bound = std::strtod(line.c_str() + key.size(), nullptr);
      found = out.noise_bound > 0.0;
    }
  }
  if (!found) return invalid_input(folder + "/parameters.txt: no positive 'Noise Bound:' line");
  Result<std::vector<double>> R = read_all_numbers(folder + "/R_ref.csv");
  Result<std::vector<double>> t = read_all_numbers(folder + "/t_ref.csv");
  Result<std::vector<double>> s = read_all_numbers(folder + "/s_ref.csv");
  for (const auto* r : {&R, &t, &s}) {
    if (!r->ok()) return r->status();
  }
  if (R->size() != 9 || t->size() != 3 || s->size() != 1) {
    return invalid_input(folder + ": R_ref.csv / t_ref.csv / s_ref.csv need 9 / 3 / 1 numbers");
  }
  out.ground_truth.rotation =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R->data());
  out.ground_truth.translation = Eigen::Vector3d((*t)[0], (*t)[1], (*t)[2]);
  out.ground_truth.scale = (*s)[0];
  return out;
}

}  // namespace concord::registration
