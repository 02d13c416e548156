#include "concord/core/rejection.h"

#include <charconv>
#include <cmath>
#include <vector>

namespace concord {
namespace {

std::vector<std::string_view> split(std::string_view text, char sep) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t pos = text.find(sep, start);
    parts.push_back(text.substr(start, pos == std::string_view::npos ? pos : pos - start));
    if (pos == std::string_view::npos) break;
    start = pos + 1;
  }
  return parts;
}

bool is_name(std::string_view s) {
  if (s.empty()) return false;
  for (const char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '_';
    if (!ok) return false;
  }
  return true;
}

Result<double> parse_positive(std::string_view token, std::string_view what,
                              std::string_view stage) {
  double value = 0.0;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || end != token.data() + token.size() || !std::isfinite(value) ||
      value <= 0.0) {
    return invalid_argument("strategy stage '" + std::string(stage) + "': " + std::string(what) +
                            " '" + std::string(token) + "' is not a positive number");
  }
  return value;
}

Result<LossStage> parse_loss_stage(std::string_view stage, const std::vector<std::string_view>& f) {
  LossStage out;
  out.kind = f[0] == "gnc" ? LossStageKind::kGnc : LossStageKind::kMEstimator;
  if (f.size() < 2 || f.size() > 3) {
    return invalid_argument("strategy stage '" + std::string(stage) + "': expected " +
                            std::string(f[0]) + ":<kernel>[:<scale>]");
  }
  Result<RobustKernel> kernel = parse_robust_kernel(f[1]);
  if (!kernel.ok()) {
    return invalid_argument("strategy stage '" + std::string(stage) + "': " +
                            kernel.status().message());
  }
  out.kernel = *kernel;
  if (out.kind == LossStageKind::kGnc && out.kernel != RobustKernel::kGemanMcClure &&
      out.kernel != RobustKernel::kTruncatedLeastSquares) {
    return invalid_argument("strategy stage '" + std::string(stage) +
                            "': GNC supports the kernels gm and tls");
  }
  if (f.size() == 3) {
    Result<double> scale = parse_positive(f[2], "scale", stage);
    if (!scale.ok()) return scale.status();
    out.scale = *scale;
  }
  return out;
}

Result<PcmStage> parse_pcm_stage(std::string_view stage, const std::vector<std::string_view>& f) {
  if (f.size() < 3 || f.size() > 4) {
    return invalid_argument("strategy stage '" + std::string(stage) +
                            "': expected pcm:<invariant>:<solver>[:<threshold>]");
  }
  if (!is_name(f[1]) || !is_name(f[2])) {
    return invalid_argument("strategy stage '" + std::string(stage) +
                            "': invariant and solver must be lower-case names");
  }
  PcmStage out{std::string(f[1]), std::string(f[2]), std::nullopt};
  if (f.size() == 4) {
    Result<double> threshold = parse_positive(f[3], "threshold", stage);
    if (!threshold.ok()) return threshold.status();
    out.threshold = *threshold;
  }
  return out;
}

Result<RansacStage> parse_ransac_stage(std::string_view stage,
                                       const std::vector<std::string_view>& f) {
  if (f.size() > 2) {
    return invalid_argument("strategy stage '" + std::string(stage) +
                            "': expected ransac[:<max_iterations>]");
  }
  RansacStage out;
  if (f.size() == 2) {
    long long iterations = 0;
    const auto [end, ec] = std::from_chars(f[1].data(), f[1].data() + f[1].size(), iterations);
    if (ec != std::errc() || end != f[1].data() + f[1].size() || iterations < 1) {
      return invalid_argument("strategy stage '" + std::string(stage) + "': max_iterations '" +
                              std::string(f[1]) + "' is not a positive integer");
    }
    out.max_iterations = iterations;
  }
  return out;
}

}  // namespace

std::string format_number(double value) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  std::string text(buffer, ec == std::errc() ? end : buffer);
  if (std::isfinite(value) && text.find_first_of(".e") == std::string::npos) text += ".0";
  return text;
}

RobustLoss LossStage::loss() const {
  return {kernel, scale ? *scale : default_robust_scale(kernel)};
}

std::string RejectionStrategy::to_string() const {
  if (is_none()) return "none";
  std::string text;
  if (pcm) {
    text = "pcm:" + pcm->invariant + ":" + pcm->solver;
    if (pcm->threshold) text.append(":").append(format_number(*pcm->threshold));
  }
  if (ransac) {
    text = "ransac";
    if (ransac->max_iterations) text.append(":").append(std::to_string(*ransac->max_iterations));
  }
  if (loss) {
    if (!text.empty()) text += "+";
    text += loss->kind == LossStageKind::kGnc ? "gnc:" : "mest:";
    text += concord::to_string(loss->kernel);
    if (loss->scale) text.append(":").append(format_number(*loss->scale));
  }
  return text;
}

Result<RejectionStrategy> RejectionStrategy::parse(std::string_view text) {
  RejectionStrategy out;
  if (text == "none") return out;
  if (text.empty()) return invalid_argument("empty strategy (valid: none, mest:..., gnc:..., pcm:..., ransac[:...])");
  for (const std::string_view stage : split(text, '+')) {
    const std::vector<std::string_view> fields = split(stage, ':');
    const std::string_view head = fields[0];
    if (head == "pcm" || head == "ransac") {
      if (out.pcm || out.ransac || out.loss) {
        return invalid_argument("strategy '" + std::string(text) +
                                "': one consensus stage (pcm or ransac), and it comes first");
      }
      if (head == "pcm") {
        Result<PcmStage> pcm = parse_pcm_stage(stage, fields);
        if (!pcm.ok()) return pcm.status();
        out.pcm = *pcm;
      } else {
        Result<RansacStage> ransac = parse_ransac_stage(stage, fields);
        if (!ransac.ok()) return ransac.status();
        out.ransac = *ransac;
      }
    } else if (head == "mest" || head == "gnc") {
      if (out.loss) {
        return invalid_argument("strategy '" + std::string(text) +
                                "': at most one mest/gnc stage");
      }
      Result<LossStage> loss = parse_loss_stage(stage, fields);
      if (!loss.ok()) return loss.status();
      out.loss = *loss;
    } else {
      return invalid_argument("strategy '" + std::string(text) + "': unknown stage '" +
                              std::string(stage) +
                              "' (valid: none, mest:<kernel>[:<scale>], gnc:<gm|tls>[:<scale>], "
                              "pcm:<invariant>:<solver>[:<threshold>], ransac[:<max_iterations>], joined by '+')");
    }
  }
  return out;
}

}  // namespace concord
