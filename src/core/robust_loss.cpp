#include "concord/core/robust_loss.h"

#include <cmath>

#include "concord/core/params.h"

namespace concord {

std::string_view to_string(RobustKernel kernel) {
  switch (kernel) {
    case RobustKernel::kHuber: return "huber";
    case RobustKernel::kCauchy: return "cauchy";
    case RobustKernel::kGemanMcClure: return "gm";
    case RobustKernel::kTukey: return "tukey";
    case RobustKernel::kWelsch: return "welsch";
    case RobustKernel::kTruncatedLeastSquares: return "tls";
  }
  return "unknown";
}

std::vector<RobustKernel> all_robust_kernels() {
  return {RobustKernel::kHuber, RobustKernel::kCauchy, RobustKernel::kGemanMcClure,
          RobustKernel::kTukey, RobustKernel::kWelsch, RobustKernel::kTruncatedLeastSquares};
}

Result<RobustKernel> parse_robust_kernel(std::string_view name) {
  for (const RobustKernel k : all_robust_kernels()) {
    if (name == to_string(k)) return k;
  }
  if (name == "geman-mcclure") return RobustKernel::kGemanMcClure;
  if (name == "truncated") return RobustKernel::kTruncatedLeastSquares;
  return invalid_argument("unknown robust kernel '" + std::string(name) +
                          "' (valid: huber, cauchy, gm, tukey, welsch, tls)");
}

double default_robust_scale(RobustKernel kernel) {
  switch (kernel) {
    case RobustKernel::kHuber: return 1.345;
    case RobustKernel::kCauchy: return 2.3849;
    case RobustKernel::kTukey: return 4.6851;
    case RobustKernel::kWelsch: return 2.9846;
    case RobustKernel::kGemanMcClure: return 3.0;
    case RobustKernel::kTruncatedLeastSquares: return 3.0;
  }
  return 1.0;
}

Status RobustLoss::validate() const {
  return validate_positive(scale, std::string(to_string(kernel)) + " scale");
}

std::array<double, 3> RobustLoss::evaluate(double s) const {
  const double c2 = scale * scale;
  switch (kernel) {
    case RobustKernel::kHuber: {
      if (s <= c2) return {s, 1.0, 0.0};
      const double r = std::sqrt(s);
      return {2.0 * scale * r - c2, scale / r, -0.5 * scale / (s * r)};
    }
    case RobustKernel::kCauchy: {
      const double inv = 1.0 / (1.0 + s / c2);
      return {c2 * std::log1p(s / c2), inv, -inv * inv / c2};
    }
    case RobustKernel::kGemanMcClure: {
      const double d = c2 + s;
      return {s * c2 / d, c2 * c2 / (d * d), -2.0 * c2 * c2 / (d * d * d)};
    }
    case RobustKernel::kTukey: {
      if (s > c2) return {c2 / 3.0, 0.0, 0.0};
      const double u = 1.0 - s / c2;
      return {c2 / 3.0 * (1.0 - u * u * u), u * u, -2.0 * u / c2};
    }
    case RobustKernel::kWelsch: {
      const double e = std::exp(-s / c2);
      return {c2 * (1.0 - e), e, -e / c2};
    }
    case RobustKernel::kTruncatedLeastSquares: {
      if (s <= c2) return {s, 1.0, 0.0};
      return {c2, 0.0, 0.0};
    }
  }
  return {s, 1.0, 0.0};
}

}  // namespace concord
