#include "concord/sim/sim_source.h"

#include <sstream>

namespace concord::sim {

bool is_sim_source(const std::string& text) { return text.rfind("sim:", 0) == 0; }

Result<SimParams> parse_sim_source(const std::string& text) {
  if (!is_sim_source(text)) return invalid_argument("'" + text + "' is not a sim: source");
  const std::size_t query = text.find('?');
  const std::string scenario = text.substr(4, query == std::string::npos ? query : query - 4);
  if (scenario != "open_pit") {
    return invalid_argument("unknown simulator scenario '" + scenario + "' (valid: open_pit)");
  }
  SimParams params;
  if (query == std::string::npos) return params;
  std::istringstream pairs(text.substr(query + 1));
  std::string pair;
  while (std::getline(pairs, pair, '&')) {
    const std::size_t eq = pair.find('=');
    if (eq == std::string::npos) {
      return invalid_argument("'" + text + "': expected key=value, got '" + pair + "'");
    }
    if (Status s = params.set(pair.substr(0, eq), pair.substr(eq + 1)); !s.ok()) return s;
  }
  if (Status s = params.validate(); !s.ok()) return s;
  return params;
}

}  // namespace concord::sim
