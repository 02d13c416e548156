#include "concord/io/dimacs.h"

#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>

namespace concord::io {
namespace {

// A cursor over one line: whitespace-separated tokens without allocating.
class LineTokens {
 public:
  LineTokens(const char* begin, const char* end) : p_(begin), end_(end) {}
  // The rest of the line after the blanks that follow the last token (no trailing '\r').
  std::string_view rest() {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\t')) ++p_;
    const char* stop = end_;
    if (stop > p_ && stop[-1] == '\r') --stop;
    return {p_, static_cast<std::size_t>(stop - p_)};
  }
  // Next token, or an empty view at the end of the line.
  std::string_view next() {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\r')) ++p_;
    const char* start = p_;
    while (p_ < end_ && *p_ != ' ' && *p_ != '\t' && *p_ != '\r') ++p_;
    return {start, static_cast<std::size_t>(p_ - start)};
  }

 private:
  const char* p_;
  const char* end_;
};

bool parse_count(std::string_view token, std::size_t& value) {
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return !token.empty() && ec == std::errc() && end == token.data() + token.size();
}

}  // namespace

Result<DimacsGraph> parse_dimacs(const std::string& text, const std::string& name) {
  DimacsGraph out;
  bool have_problem = false;
  std::size_t n = 0, line_number = 0, edges_read = 0, duplicates = 0, self_loops = 0;
  std::size_t first_duplicate = 0, first_self_loop = 0, weight_lines = 0;
  auto error = [&](const std::string& what) {
    return invalid_input(name + ":" + std::to_string(line_number) + ": " + what);
  };
  const char* p = text.data();
  const char* const end = text.data() + text.size();
  while (p < end) {
    const char* line_end = static_cast<const char*>(std::memchr(p, '\n', end - p));
    if (line_end == nullptr) line_end = end;
    ++line_number;
    LineTokens tokens(p, line_end);
    p = line_end + 1;
    const std::string_view kind = tokens.next();
    if (kind.empty()) continue;
    if (kind == "c") {
      const std::string_view rest = tokens.rest();
      out.comments.emplace_back(rest);
      continue;
    }
    if (kind == "e") {
      if (!have_problem) return error("edge line before the 'p edge' line");
      std::size_t u = 0, v = 0;
      if (!parse_count(tokens.next(), u) || !parse_count(tokens.next(), v) ||
          !tokens.next().empty()) {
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
    } else if (kind == "p") {
      if (have_problem) return error("second 'p' line");
      const std::string_view format = tokens.next();
      const std::string_view vertices = tokens.next(), edges = tokens.next();
      if ((format != "edge" && format != "col") || edges.empty() || !tokens.next().empty()) {
        return error("expected 'p edge <vertices> <edges>'");
      }
      if (!parse_count(vertices, n) || !parse_count(edges, out.declared_edges)) {
        return error("vertex and edge counts must be non-negative integers");
      }
      // The graph is dense bitsets, N^2 / 8 bytes: 2^16 vertices take 512 MB, and the largest
      // dense benchmarks (DIMACS, BHOSLIB) have 4000.
      if (n > kMaxDimacsVertices) {
        return error(std::to_string(n) + " vertices would need " +
                     std::to_string(n / 1024 * (n / 1024) / 8) +
                     " MB of adjacency bitsets; at most " + std::to_string(kMaxDimacsVertices) +
                     " vertices (concord's graphs are dense)");
      }
      out.graph = ConsistencyGraph(n);
      have_problem = true;
    } else if (kind == "n") {
      // Vertex weights (the weighted-clique variant of the format): checked, then ignored.
      if (!have_problem) return error("vertex weight line before the 'p edge' line");
      std::size_t v = 0;
      const std::string_view id = tokens.next(), weight = tokens.next();
      double w = 0.0;
      const auto [weight_end, ec] =
          std::from_chars(weight.data(), weight.data() + weight.size(), w);
      if (!parse_count(id, v) || weight.empty() || ec != std::errc() ||
          weight_end != weight.data() + weight.size() || !tokens.next().empty()) {
        return error("expected 'n <vertex> <weight>'");
      }
      if (v < 1 || v > n) return error("vertex out of range 1.." + std::to_string(n));
      ++weight_lines;
    } else {
      return error("unknown line type '" + std::string(kind) + "' (expected c, p, e or n)");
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
  if (weight_lines > 0) {
    out.warnings.push_back(name + ": " + std::to_string(weight_lines) +
                           " vertex weight line(s) ignored (concord finds maximum-cardinality "
                           "cliques)");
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

Status write_dimacs(const ConsistencyGraph& graph, const std::string& path,
                    const std::vector<std::string>& comments) {
  std::ofstream file(path);
  if (!file) return io_error(path + ": cannot open for writing");
  for (const std::string& comment : comments) file << "c " << comment << '\n';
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
