#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "concord/io/dimacs.h"
#include "support/test_support.h"

namespace concord::io {
namespace {

TEST(Dimacs, ParsesEdgesAndComments) {
  const Result<DimacsGraph> g =
      parse_dimacs("c a triangle and a pendant\np edge 4 4\ne 1 2\ne 2 3\ne 1 3\ne 3 4\n", "t");
  ASSERT_TRUE(g.ok()) << g.status().message();
  EXPECT_EQ(g->graph.num_vertices(), 4u);
  EXPECT_EQ(g->graph.num_edges(), 4u);
  EXPECT_TRUE(g->graph.has_edge(0, 2));
  EXPECT_TRUE(g->graph.has_edge(3, 2));
  EXPECT_TRUE(g->warnings.empty());
  EXPECT_EQ(g->comments, std::vector<std::string>{"a triangle and a pendant"});
}

TEST(Dimacs, KeepsCommentTextAndWritesComments) {
  const Result<DimacsGraph> g = parse_dimacs(
      "c\t  warm start (2 vertices): 1 2  \r\nc\np edge 2 1\nc after the p line\ne 1 2\n", "t");
  ASSERT_TRUE(g.ok()) << g.status().message();
  EXPECT_EQ(g->comments,
            (std::vector<std::string>{"warm start (2 vertices): 1 2  ", "", "after the p line"}));
  const std::string path =
      (std::filesystem::temp_directory_path() / "concord_comments.clq").string();
  ASSERT_TRUE(write_dimacs(g->graph, path, {"first", "second: 1 2"}).ok());
  const Result<DimacsGraph> back = read_dimacs(path);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->comments, (std::vector<std::string>{"first", "second: 1 2"}));
  EXPECT_EQ(back->graph.num_edges(), 1u);
  std::remove(path.c_str());
}

TEST(Dimacs, AcceptsColProblemLine) {
  const Result<DimacsGraph> g = read_dimacs(test::shared_data("dimacs/C125.9.clq"));
  ASSERT_TRUE(g.ok()) << g.status().message();
  EXPECT_EQ(g->graph.num_vertices(), 125u);
  EXPECT_EQ(g->graph.num_edges(), 6963u);
}

TEST(Dimacs, DuplicatesAndSelfLoopsAreWarnings) {
  const Result<DimacsGraph> g = parse_dimacs("p edge 3 4\ne 1 2\ne 2 1\ne 3 3\ne 2 3\n", "dup");
  ASSERT_TRUE(g.ok());
  EXPECT_EQ(g->graph.num_edges(), 2u);
  ASSERT_EQ(g->warnings.size(), 2u);
  EXPECT_NE(g->warnings[0].find("duplicate edge line(s) ignored (first at line 3)"),
            std::string::npos);
  EXPECT_NE(g->warnings[1].find("self-loop(s) ignored (first at line 4)"), std::string::npos);
}

// The weighted variant's vertex lines: checked like edge lines, then ignored with a warning
// (the graph is the same as without them).
TEST(Dimacs, VertexWeightLinesAreAWarning) {
  const Result<DimacsGraph> g = parse_dimacs("p edge 3 2\nn 1 5\nn 3 -0.5\ne 1 2\ne 2 3\n", "w");
  ASSERT_TRUE(g.ok()) << g.status().message();
  EXPECT_EQ(g->graph.num_edges(), 2u);
  ASSERT_EQ(g->warnings.size(), 1u);
  EXPECT_NE(g->warnings[0].find("w: 2 vertex weight line(s) ignored"), std::string::npos);
}

TEST(Dimacs, EdgeCountMismatchIsAWarning) {
  const Result<DimacsGraph> g = parse_dimacs("p edge 3 5\ne 1 2\n", "short");
  ASSERT_TRUE(g.ok());
  ASSERT_EQ(g->warnings.size(), 1u);
  EXPECT_NE(g->warnings[0].find("declares 5 edges, file has 1"), std::string::npos);
}

TEST(Dimacs, MalformedLinesNameFileAndLine) {
  struct Case {
    const char* text;
    const char* expected;
  };
  for (const Case& c :
       {Case{"e 1 2\n", "bad.clq:1: edge line before"},
        Case{"p edge 3 1\ne 1 4\n", "bad.clq:2: vertex out of range 1..3"},
        Case{"p edge 3 1\ne 0 1\n", "bad.clq:2: vertex out of range"},
        Case{"p edge 3 1\ne 1 x\n", "bad.clq:2: expected 'e <u> <v>'"},
        Case{"p edge 3 1\ne 1 2 3\n", "bad.clq:2: expected 'e <u> <v>'"},
        Case{"p edge three 1\n", "bad.clq:1: vertex and edge counts"},
        Case{"p edge 3\n", "bad.clq:1: expected 'p edge"},
        Case{"p edge 3 0\np edge 3 0\n", "bad.clq:2: second 'p' line"},
        Case{"c only\n\nq 1 2\n", "bad.clq:3: unknown line type 'q'"},
        Case{"n 1 2\np edge 3 0\n", "bad.clq:1: vertex weight line before"},
        Case{"p edge 3 0\nn 4 1\n", "bad.clq:2: vertex out of range 1..3"},
        Case{"p edge 3 0\nn 1 heavy\n", "bad.clq:2: expected 'n <vertex> <weight>'"},
        Case{"p edge 3 0\nn 1\n", "bad.clq:2: expected 'n <vertex> <weight>'"},
        Case{"c nothing\n", "bad.clq: no 'p edge' line"},
        // Dense bitsets: 200000 vertices took 4.9 GB and 24 s before this check.
        Case{"p col 200000 1\ne 1 2\n",
             "bad.clq:1: 200000 vertices would need 4753 MB of adjacency "
             "bitsets; at most 65536 vertices"}}) {
    const Result<DimacsGraph> g = parse_dimacs(c.text, "bad.clq");
    ASSERT_FALSE(g.ok()) << c.text;
    EXPECT_EQ(g.status().code(), StatusCode::kInvalidInput);
    EXPECT_NE(g.status().message().find(c.expected), std::string::npos) << g.status().message();
  }
}

TEST(Dimacs, MissingFileIsAnIoError) {
  const Result<DimacsGraph> g = read_dimacs("/nonexistent/graph.clq");
  EXPECT_EQ(g.status().code(), StatusCode::kIoError);
  EXPECT_NE(g.status().message().find("/nonexistent/graph.clq"), std::string::npos);
}

TEST(Dimacs, WriteReadRoundTrip) {
  const ConsistencyGraph g = test::random_graph(77, 0.3, 4);
  const std::string path =
      (std::filesystem::temp_directory_path() / "concord_roundtrip.clq").string();
  ASSERT_TRUE(write_dimacs(g, path).ok());
  const Result<DimacsGraph> back = read_dimacs(path);
  std::remove(path.c_str());
  ASSERT_TRUE(back.ok());
  for (std::size_t u = 0; u < 77; ++u) {
    for (std::size_t v = 0; v < 77; ++v) ASSERT_EQ(g.has_edge(u, v), back->graph.has_edge(u, v));
  }
}

}  // namespace
}  // namespace concord::io
