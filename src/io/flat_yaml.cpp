#include "concord/io/flat_yaml.h"

#include <sstream>

namespace concord::io {
namespace {

std::string trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const std::size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

std::string unquote(const std::string& s) {
  if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front()) {
    return s.substr(1, s.size() - 2);
  }
  return s;
}

}  // namespace

Result<std::map<std::string, FlatYamlValue>> parse_flat_yaml(const std::string& text,
                                                         const std::string& name) {
  std::map<std::string, FlatYamlValue> out;
  std::istringstream in(text);
  std::string raw, section;
  std::size_t number = 0;
  while (std::getline(in, raw)) {
    ++number;
    const std::string where = name + ":" + std::to_string(number) + ": ";
    std::string line = raw;
    for (std::size_t k = 0; k < line.size(); ++k) {
      if (line[k] == '#' && (k == 0 || line[k - 1] == ' ' || line[k - 1] == '\t')) {
        line.resize(k);
        break;
      }
    }
    if (trim(line).empty()) continue;
    if (line.find('\t') != std::string::npos) return invalid_input(where + "tabs are not allowed");
    const std::size_t indent = line.find_first_not_of(' ');
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) return invalid_input(where + "expected 'key: value'");
    const std::string key = trim(line.substr(indent, colon - indent));
    const std::string value = trim(line.substr(colon + 1));
    if (key.empty()) return invalid_input(where + "empty key");
    std::string full;
    if (indent == 0) {
      section.clear();
      if (value.empty()) {
        section = key;
        continue;
      }
      full = key;
    } else {
      if (section.empty()) return invalid_input(where + "indented key outside a section");
      if (value.empty()) return invalid_input(where + "only one level of nesting is supported");
      full = section + "." + key;
    }
    FlatYamlValue v;
    v.line = number;
    if (value.front() == '[') {
      if (value.back() != ']') return invalid_input(where + "unterminated list");
      v.is_list = true;
      std::istringstream items(value.substr(1, value.size() - 2));
      std::string item;
      while (std::getline(items, item, ',')) {
        if (!trim(item).empty()) v.items.push_back(unquote(trim(item)));
      }
    } else {
      v.items.push_back(unquote(value));
    }
    if (!out.emplace(full, v).second) return invalid_input(where + "duplicate key '" + full + "'");
  }
  return out;
}

}  // namespace concord::io
