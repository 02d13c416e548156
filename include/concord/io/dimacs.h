// DIMACS clique/colouring graph files (.clq, .col): `c` comment lines, one `p edge N M` (or
// `p col N M`) line, then `e u v` edge lines with 1-based vertices.
//
// Duplicate edges, self-loops and an edge count different from M are tolerated and reported in
// `warnings`; anything else malformed is an error naming the file and line. Graphs are dense
// bitsets (N^2 / 8 bytes), so more than kMaxDimacsVertices vertices is an error too.
#pragma once

#include <string>
#include <vector>

#include "concord/core/consistency_graph.h"
#include "concord/core/result.h"

namespace concord::io {

inline constexpr std::size_t kMaxDimacsVertices = std::size_t{1} << 16;  // 512 MB of bitsets

struct DimacsGraph {
  ConsistencyGraph graph;
  std::size_t declared_edges = 0;
  std::vector<std::string> warnings;
  // The text of each `c` line after the `c` (leading blanks removed), in file order.
  std::vector<std::string> comments;
};

Result<DimacsGraph> read_dimacs(const std::string& path);
// Parses DIMACS text; `name` is used in messages in place of a path.
Result<DimacsGraph> parse_dimacs(const std::string& text, const std::string& name);
// Writes the graph as DIMACS (edges u < v, 1-based), each of `comments` first as a `c` line.
Status write_dimacs(const ConsistencyGraph& graph, const std::string& path,
                    const std::vector<std::string>& comments = {});

}  // namespace concord::io
