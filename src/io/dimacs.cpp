#include "concord/io/dimacs.h"

#include <charconv>
#include <fstream>
#include <sstream>

namespace concord::io {
namespace {

std::vector<std::string_view> tokens(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

bool parse_count(std::string_view token, std::size_t& value) {
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && end == token.data() + token.size();
}

}  // namespace

Result<DimacsGraph> parse_dimacs(const std::string& text, const std::string& name) {
  DimacsGraph out;
  bool have_problem = false;
  std::size_t n = 0, line_number = 0, edges_read = 0, duplicates = 0, self_loops = 0;
  std::size_t first_duplicate = 0, first_self_loop = 0;
  std::istringstream stream(text);
  std::string line;
  auto error = [&](const std::string& what) {
    return invalid_input(name + ":" + std::to_string(line_number) + ": " + what);
  };
  while (std::getline(stream, line)) {
    ++line_number;
    const std::vector<std::string_view> t = tokens(line);
    if (t.empty() || t[0] == "c") continue;
    if (t[0] == "p") {
      if (have_problem) return error("second 'p' line");
      if (t.size() != 4 || (t[1] != "edge" && t[1] != "col")) {
        return error("expected 'p edge <vertices> <edges>'");
      }
      if (!parse_count(t[2], n) || !parse_count(t[3], out.declared_edges)) {
        return error("vertex and edge counts must be non-negative integers");
      }
      if (n > (std::size_t{1} << 20)) return error("more than 2^20 vertices is not supported");
      out.graph = ConsistencyGraph(n);
      have_problem = true;
    } else if (t[0] == "e") {
      if (!have_problem) return error("edge line before the 'p edge' line");
      std::size_t u = 0, v = 0;
      if (t.size() != 3 || !parse_count(t[1], u) || !parse_count(t[2], v)) {
        return error("expected 'e <u> <v>' with integer vertices");
      }
      if (u < 1 || u > n || v < 1 || v > n) {
        return error("vertex out of range 1.." + std::to_string(n));
      }
      ++edges_read;
      if (u == v) {
        if (self_loops++ == 0) first_self_loop = line_number;
        continue;
      }
      if (out.graph.has_edge(u - 1, v - 1)) {
        if (duplicates++ == 0) first_duplicate = line_number;
        continue;
      }
      out.graph.add_edge(u - 1, v - 1);
    } else {
      return error("unknown line type '" + std::string(t[0]) + "' (expected c, p or e)");
    }
  }
  if (!have_problem) return invalid_input(name + ": no 'p edge' line");
  if (duplicates > 0) {
    out.warnings.push_back(name + ": " + std::to_string(duplicates) +
                           " duplicate edge line(s) ignored (first at line " +
                           std::to_string(first_duplicate) + ")");
  }
  if (self_loops > 0) {
    out.warnings.push_back(name + ": " + std::to_string(self_loops) +
                           " self-loop(s) ignored (first at line " +
                           std::to_string(first_self_loop) + ")");
  }
  if (edges_read != out.declared_edges) {
    out.warnings.push_back(name + ": header declares " + std::to_string(out.declared_edges) +
                           " edges, file has " + std::to_string(edges_read) + " edge lines");
  }
  return out;
}

Result<DimacsGraph> read_dimacs(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return io_error(path + ": cannot open file");
  std::ostringstream buffer;
  buffer << file.rdbuf();
  if (file.bad()) return io_error(path + ": read error");
  return parse_dimacs(buffer.str(), path);
}

Status write_dimacs(const ConsistencyGraph& graph, const std::string& path) {
  std::ofstream file(path);
  if (!file) return io_error(path + ": cannot open for writing");
  file << "p edge " << graph.num_vertices() << ' ' << graph.num_edges() << '\n';
  for (std::size_t u = 0; u < graph.num_vertices(); ++u) {
    for (const std::size_t v : graph.neighbors(u)) {
      if (v > u) file << "e " << u + 1 << ' ' << v + 1 << '\n';
    }
  }
  if (!file) return io_error(path + ": write error");
  return ok_status();
}

}  // namespace concord::io
