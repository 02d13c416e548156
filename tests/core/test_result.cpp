#include <gtest/gtest.h>

#include <cmath>

#include "concord/core/params.h"
#include "concord/core/result.h"

namespace concord {
namespace {

TEST(Status, DefaultIsOk) {
  const Status s;
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(s.to_string(), "ok");
}

TEST(Status, CarriesCodeAndMessage) {
  const Status s = invalid_input("scan.bin: record 3: x is NaN");
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_EQ(s.to_string(), "invalid_input: scan.bin: record 3: x is NaN");
}

TEST(ResultT, HoldsValueOrStatus) {
  Result<int> good = 7;
  ASSERT_TRUE(good.ok());
  EXPECT_EQ(*good, 7);
  Result<int> bad = io_error("missing.txt: cannot open file");
  EXPECT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kIoError);
}

TEST(Params, ThreadCountRules) {
  EXPECT_GE(resolve_thread_count(0), 1);
  EXPECT_EQ(resolve_thread_count(3), 3);
  EXPECT_TRUE(validate_thread_count(0, "threads").ok());
  const Status s = validate_thread_count(-1, "graph threads");
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("graph threads"), std::string::npos);
  EXPECT_FALSE(validate_positive(std::nan(""), "eps").ok());
  EXPECT_FALSE(validate_positive(0.0, "eps").ok());
  EXPECT_TRUE(validate_positive(1e-9, "eps").ok());
}

}  // namespace
}  // namespace concord
