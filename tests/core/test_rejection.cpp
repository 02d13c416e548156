#include <gtest/gtest.h>

#include "concord/core/rejection.h"

namespace concord {
namespace {

TEST(RejectionStrategy, CanonicalStringsRoundTrip) {
  for (const char* text :
       {"none", "mest:huber", "mest:huber:1.0", "mest:cauchy:2.5", "gnc:tls", "gnc:gm:2.0",
        "pcm:euclidean:greedy", "pcm:mahalanobis:exact", "pcm:euclidean:exact:0.25",
        "pcm:mahalanobis:kcore:6.63+mest:huber:1.345", "pcm:euclidean:greedy+gnc:tls:3.0",
        "mest:welsch:1e-05", "mest:tukey", "ransac", "ransac:5000", "ransac:100+mest:tls:3.0"}) {
    const Result<RejectionStrategy> parsed = RejectionStrategy::parse(text);
    ASSERT_TRUE(parsed.ok()) << text << ": " << parsed.status().message();
    EXPECT_EQ(parsed->to_string(), text);
    EXPECT_EQ(*RejectionStrategy::parse(parsed->to_string()), *parsed);
  }
}

TEST(RejectionStrategy, FieldsAreParsed) {
  const RejectionStrategy s = *RejectionStrategy::parse("pcm:mahalanobis:exact:3.84+mest:gm");
  ASSERT_TRUE(s.pcm.has_value());
  EXPECT_EQ(s.pcm->invariant, "mahalanobis");
  EXPECT_EQ(s.pcm->solver, "exact");
  EXPECT_DOUBLE_EQ(*s.pcm->threshold, 3.84);
  ASSERT_TRUE(s.loss.has_value());
  EXPECT_EQ(s.loss->kind, LossStageKind::kMEstimator);
  EXPECT_EQ(s.loss->kernel, RobustKernel::kGemanMcClure);
  EXPECT_FALSE(s.loss->scale.has_value());
  EXPECT_DOUBLE_EQ(s.loss->loss().scale, default_robust_scale(RobustKernel::kGemanMcClure));
  EXPECT_TRUE(RejectionStrategy::parse("none")->is_none());
  const RejectionStrategy r = *RejectionStrategy::parse("ransac:250+gnc:tls");
  ASSERT_TRUE(r.ransac.has_value());
  EXPECT_FALSE(r.pcm.has_value());
  EXPECT_EQ(*r.ransac->max_iterations, 250);
  EXPECT_EQ(r.loss->kind, LossStageKind::kGnc);
  EXPECT_FALSE(r.is_none());
  EXPECT_FALSE(RejectionStrategy::parse("ransac")->ransac->max_iterations.has_value());
}

TEST(RejectionStrategy, AliasesNormalise) {
  EXPECT_EQ(RejectionStrategy::parse("mest:geman-mcclure:2")->to_string(), "mest:gm:2.0");
}

TEST(RejectionStrategy, ErrorsNameTheProblem) {
  struct Case {
    const char* text;
    const char* expected;
  };
  for (const Case& c : {Case{"", "empty"}, Case{"mest", "mest:<kernel>"},
                        Case{"mest:lorentz", "unknown robust kernel"},
                        Case{"gnc:huber", "gm and tls"}, Case{"pcm:euclidean", "pcm:<invariant>"},
                        Case{"pcm:euclidean:exact:-1", "not a positive number"},
                        Case{"mest:huber:abc", "not a positive number"},
                        Case{"lmeds", "unknown stage"}, Case{"ransac:0", "positive integer"},
                        Case{"ransac:1.5", "positive integer"}, Case{"ransac:1:2", "ransac["},
                        Case{"pcm:euclidean:exact+ransac", "one consensus stage"},
                        Case{"mest:huber+mest:cauchy", "at most one"},
                        Case{"mest:huber+pcm:euclidean:exact", "comes first"},
                        Case{"pcm:Euclid:exact", "lower-case"}}) {
    const Result<RejectionStrategy> r = RejectionStrategy::parse(c.text);
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(r.status().message().find(c.expected), std::string::npos)
        << c.text << " -> " << r.status().message();
  }
}

TEST(FormatNumber, ShortestWithOneDecimal) {
  EXPECT_EQ(format_number(1.0), "1.0");
  EXPECT_EQ(format_number(0.25), "0.25");
  EXPECT_EQ(format_number(6.63), "6.63");
  EXPECT_EQ(format_number(100.0), "100.0");
  EXPECT_EQ(format_number(1e-5), "1e-05");
}

}  // namespace
}  // namespace concord
