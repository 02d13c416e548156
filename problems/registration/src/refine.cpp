#include "concord/registration/refine.h"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <memory>

#include "concord/solvers/ceres_loss.h"

namespace concord::registration {
namespace {

struct SimilarityResidual {
  SimilarityResidual(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Matrix3d& L)
      : p_(p), q_(q), L_(L) {}
  template <typename T>
  bool operator()(const T* quaternion, const T* translation, const T* log_scale, T* out) const {
    const Eigen::Map<const Eigen::Quaternion<T>> rotation(quaternion);  // x, y, z, w
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t(translation);
    const Eigen::Matrix<T, 3, 1> predicted =
        ceres::exp(log_scale[0]) * (rotation * p_.cast<T>()) + t;
    Eigen::Map<Eigen::Matrix<T, 3, 1>> r(out);
    r = L_.cast<T>() * (q_.cast<T>() - predicted);
    return true;
  }
  Eigen::Vector3d p_, q_;
  Eigen::Matrix3d L_;
};

}  // namespace

Status RefineParams::validate() const {
  if (!(std::isfinite(isotropic_sigma) && isotropic_sigma > 0.0)) {
    return invalid_argument("refine isotropic_sigma must be finite and > 0");
  }
  if (loss) {
    if (Status s = loss->validate(); !s.ok()) return s;
  }
  if (max_iterations < 1) return invalid_argument("refine max_iterations must be >= 1");
  return ok_status();
}

Result<RefineResult> refine_similarity(const CorrespondenceSet& set,
                                       const std::vector<std::size_t>& indices,
                                       const geometry::Similarity& initial,
                                       const RefineParams& params) {
  if (Status s = params.validate(); !s.ok()) return s;
  std::vector<std::size_t> used = indices;
  if (used.empty()) {
    for (std::size_t i = 0; i < set.size(); ++i) used.push_back(i);
  }
  if (used.size() < 3) {
    return Status(StatusCode::kTooFewCorrespondences,
                  "refinement needs >= 3 correspondences, got " + std::to_string(used.size()));
  }
  if (!(initial.scale > 0.0)) return invalid_argument("refinement: initial scale must be > 0");

  Eigen::Quaterniond q(initial.rotation);
  q.normalize();
  double quaternion[4] = {q.x(), q.y(), q.z(), q.w()};
  double translation[3] = {initial.translation.x(), initial.translation.y(),
                           initial.translation.z()};
  double log_scale = std::log(initial.scale);

  std::vector<Eigen::Matrix3d> sqrt_info(used.size());
  const Eigen::Matrix3d isotropic = Eigen::Matrix3d::Identity() / params.isotropic_sigma;
  for (std::size_t k = 0; k < used.size(); ++k) {
    if (!set.has_covariances()) {
      sqrt_info[k] = isotropic;
      continue;
    }
    const std::size_t i = used[k];
    const Eigen::Matrix3d cov =
        set.target_covariance[i] + initial.scale * initial.scale * initial.rotation *
                                       set.source_covariance[i] * initial.rotation.transpose();
    // L = U^T from the Cholesky factor of the information matrix: L^T L = cov^-1.
    const Eigen::LLT<Eigen::Matrix3d> llt(cov.inverse());
    if (!cov.allFinite() || llt.info() != Eigen::Success || cov.determinant() <= 0.0) {
      return invalid_input("refinement: correspondence " + std::to_string(i) +
                           " has a singular combined covariance");
    }
    sqrt_info[k] = llt.matrixU();
  }

  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  problem.AddParameterBlock(quaternion, 4, new ceres::EigenQuaternionManifold);
  problem.AddParameterBlock(translation, 3);
  problem.AddParameterBlock(&log_scale, 1);
  if (!params.estimate_scale) problem.SetParameterBlockConstant(&log_scale);
  for (std::size_t k = 0; k < used.size(); ++k) {
    const std::size_t i = used[k];
    auto* cost = new ceres::AutoDiffCostFunction<SimilarityResidual, 3, 4, 3, 1>(
        new SimilarityResidual(set.source[i], set.target[i], sqrt_info[k]));
    ceres::LossFunction* loss =
        params.loss ? solvers::make_ceres_loss(*params.loss).release() : nullptr;
    problem.AddResidualBlock(cost, loss, quaternion, translation, &log_scale);
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = params.max_iterations;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);

  RefineResult out;
  out.iterations = static_cast<int>(summary.iterations.size());
  const Eigen::Quaterniond solved(quaternion[3], quaternion[0], quaternion[1], quaternion[2]);
  out.estimate.rotation = solved.normalized().toRotationMatrix();
  out.estimate.translation = Eigen::Vector3d(translation[0], translation[1], translation[2]);
  out.estimate.scale = std::exp(log_scale);
  if (!out.estimate.rotation.allFinite() || !out.estimate.translation.allFinite() ||
      !std::isfinite(out.estimate.scale)) {
    return Status(StatusCode::kDiverged, "refinement produced a non-finite estimate");
  }
  out.residual_norms_sq.resize(used.size());
  for (std::size_t k = 0; k < used.size(); ++k) {
    const std::size_t i = used[k];
    out.residual_norms_sq[k] =
        (sqrt_info[k] * (set.target[i] - out.estimate.apply(set.source[i]))).squaredNorm();
  }

  if (params.compute_covariance) {
    ceres::Covariance::Options cov_options;
    cov_options.algorithm_type = ceres::DENSE_SVD;
    cov_options.null_space_rank = 0;  // rank deficiency fails instead of a pseudo-inverse
    ceres::Covariance covariance(cov_options);
    std::vector<const double*> blocks = {quaternion, translation};
    if (params.estimate_scale) blocks.push_back(&log_scale);
    if (covariance.Compute(blocks, &problem)) {
      const int dim = params.estimate_scale ? 7 : 6;
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c(dim, dim);
      if (covariance.GetCovarianceMatrixInTangentSpace(blocks, c.data()) && c.allFinite()) {
        // Ceres' quaternion tangent d is half the rotation vector (Plus = [cos|d|, sin|d| d/|d|]
        // * q rotates by 2|d|): rescale the rotation block to radians of rotation.
        Eigen::VectorXd to_rotation_vector = Eigen::VectorXd::Ones(dim);
        to_rotation_vector.head<3>().setConstant(2.0);
        out.covariance = to_rotation_vector.asDiagonal() * c * to_rotation_vector.asDiagonal();
      }
    }
  }
  return out;
}

}  // namespace concord::registration
