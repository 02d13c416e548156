#include "concord/core/clique.h"

#include <cmath>

#include "concord/core/params.h"

namespace concord {

Status CliqueOptions::validate() const {
  if (!std::isfinite(time_limit_s) || time_limit_s < 0.0) {
    return invalid_argument("clique time_limit_s must be finite and >= 0 (0 = none), got " +
                            std::to_string(time_limit_s));
  }
  return validate_thread_count(threads, "clique threads");
}

Status CliqueOptions::validate(const ConsistencyGraph& graph) const {
  if (Status s = validate(); !s.ok()) return s;
  if (!graph.is_clique(initial_clique)) {
    return invalid_argument("initial_clique (" + std::to_string(initial_clique.size()) +
                            " vertices) is not a clique of the " +
                            std::to_string(graph.num_vertices()) + "-vertex graph");
  }
  return ok_status();
}

void CliqueSolverRegistry::add(const std::string& name, const std::string& description,
                               Factory factory) {
  entries_[name] = Entry{description, std::move(factory)};
}

bool CliqueSolverRegistry::contains(std::string_view name) const {
  return entries_.find(name) != entries_.end();
}

Result<std::unique_ptr<MaxCliqueSolver>> CliqueSolverRegistry::create(std::string_view name) const {
  const auto it = entries_.find(name);
  if (it == entries_.end()) {
    std::string valid;
    for (const auto& [key, entry] : entries_) valid += (valid.empty() ? "" : ", ") + key;
    return invalid_argument("unknown clique solver '" + std::string(name) + "' (valid: " + valid +
                            ")");
  }
  return it->second.factory();
}

std::vector<std::string> CliqueSolverRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [key, entry] : entries_) out.push_back(key);
  return out;
}

std::string CliqueSolverRegistry::description(std::string_view name) const {
  const auto it = entries_.find(name);
  return it == entries_.end() ? std::string() : it->second.description;
}

}  // namespace concord
