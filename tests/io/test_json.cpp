#include <gtest/gtest.h>

#include <limits>

#include "concord/io/json.h"

namespace concord::io {
namespace {

TEST(Json, SerialisesInInsertionOrder) {
  Json j = Json::object();
  j["b"] = 1;
  j["a"] = "x";
  j["c"] = Json::array_of(std::vector<int>{1, 2, 3});
  j["d"]["nested"] = true;
  j["e"] = 0.25;
  j["f"] = nullptr;
  EXPECT_EQ(j.dump(), R"({"b":1,"a":"x","c":[1,2,3],"d":{"nested":true},"e":0.25,"f":null})");
}

TEST(Json, EscapesStrings) {
  EXPECT_EQ(json_quote("a\"b\\c\nd\te\x01"), R"("a\"b\\c\nd\te\u0001")");
}

TEST(Json, NonFiniteNumbersAreNull) {
  Json j = Json::array();
  j.push_back(std::numeric_limits<double>::quiet_NaN());
  j.push_back(std::numeric_limits<double>::infinity());
  j.push_back(1e300);
  EXPECT_EQ(j.dump(), "[null,null,1e+300]");
}

TEST(Json, NumbersRoundTrip) {
  Json j = Json::array();
  j.push_back(0.1);
  j.push_back(6.63);
  j.push_back(-3);
  EXPECT_EQ(j.dump(), "[0.1,6.63,-3]");
}

TEST(Json, PrettyPrint) {
  Json j = Json::object();
  j["k"] = Json::array_of(std::vector<int>{1});
  EXPECT_EQ(j.dump(2), "{\n  \"k\": [\n    1\n  ]\n}");
}

}  // namespace
}  // namespace concord::io

namespace concord::io {
namespace {

TEST(JsonParse, RoundTripsItsOwnOutput) {
  Json j = Json::object();
  j["name"] = "pcm:mahalanobis:exact";
  j["rpe"]["1"]["trans_rmse_m"] = 0.0123;
  j["list"] = Json::array_of(std::vector<double>{1.5, -2.0, 1e-9});
  j["flag"] = false;
  j["none"] = nullptr;
  j["text"] = "quote\" backslash\\ newline\n";
  std::string error;
  const std::optional<Json> back = Json::parse(j.dump(), &error);
  ASSERT_TRUE(back.has_value()) << error;
  EXPECT_EQ(back->dump(), j.dump());
  EXPECT_EQ(back->find("rpe")->find("1")->find("trans_rmse_m")->as_number(), 0.0123);
  EXPECT_EQ(back->find("name")->as_string(), "pcm:mahalanobis:exact");
  EXPECT_EQ(back->find("list")->as_array().size(), 3u);
  EXPECT_TRUE(back->find("none")->is_null());
}

TEST(JsonParse, UnicodeEscapes) {
  const std::optional<Json> j = Json::parse(R"("\u00e9\ud83d\ude00")");
  ASSERT_TRUE(j.has_value());
  EXPECT_EQ(j->as_string(), "\xC3\xA9\xF0\x9F\x98\x80");
}

TEST(JsonParse, ErrorsGiveOffset) {
  for (const char* bad : {"", "{", "[1,]", "{\"a\" 1}", "{\"a\":1,}", "tru", "01x", "\"abc",
                          "1.", "[1] 2", "{1:2}", "\"\\q\""}) {
    std::string error;
    EXPECT_FALSE(Json::parse(bad, &error).has_value()) << bad;
    EXPECT_NE(error.find("JSON offset"), std::string::npos) << bad;
  }
}

}  // namespace
}  // namespace concord::io
