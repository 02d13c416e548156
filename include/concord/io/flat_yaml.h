// The small YAML subset concord's configuration files use (meta.yaml, simulator scenarios):
// `key: value` at the top level, `section:` followed by indented `key: value` lines (one level
// of nesting), inline lists `[a, b, c]`, quoted or bare scalars, `#` comments. Keys flatten to
// "section.key". Anything else (tabs, deeper nesting, block lists, duplicates) is an error
// naming the line, so a typo never passes silently.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "concord/core/result.h"

namespace concord::io {

struct FlatYamlValue {
  std::vector<std::string> items;  // one item for a scalar
  bool is_list = false;
  std::size_t line = 0;
};

Result<std::map<std::string, FlatYamlValue>> parse_flat_yaml(const std::string& text,
                                                             const std::string& name);

}  // namespace concord::io
