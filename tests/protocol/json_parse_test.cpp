// JSON parsing with a depth limit: the depth scan, and the errors a hostile line gets.
#include <gtest/gtest.h>

#include <string>

#include "sph/protocol/json_parse.hpp"
#include "sph/protocol/rpc_error.hpp"

namespace sph::protocol {
namespace {

ErrorCode code_of(std::string_view text, std::size_t max_depth) {
  try {
    parse_json(text, max_depth);
  } catch (const RpcError& e) {
    return e.code();
  }
  return ErrorCode::kInternalError;  // "no error" for these tests
}

TEST(JsonParse, MeasuresNestingOutsideStrings) {
  EXPECT_EQ(json_nesting_depth("1"), 0u);
  EXPECT_EQ(json_nesting_depth("{}"), 1u);
  EXPECT_EQ(json_nesting_depth(R"({"a":[1,{"b":[]}]})"), 4u);
  EXPECT_EQ(json_nesting_depth(R"({"a":"[[[[{{{{"})"), 1u);
  EXPECT_EQ(json_nesting_depth(R"({"a":"\"[[[["})"), 1u);
  EXPECT_EQ(json_nesting_depth(R"(["\\",[]])"), 2u);
}

TEST(JsonParse, AcceptsUpToTheLimitAndRejectsBeyond) {
  const std::string at_limit = std::string(64, '[') + std::string(64, ']');
  EXPECT_NO_THROW(parse_json(at_limit, 64));
  const std::string over = std::string(65, '[') + std::string(65, ']');
  EXPECT_EQ(code_of(over, 64), ErrorCode::kTooLarge);
  // 100 000 levels, as an attacker sends them: refused before any parse.
  const std::string hostile = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_EQ(code_of(hostile, 64), ErrorCode::kTooLarge);
}

TEST(JsonParse, ReportsGarbageAsParseError) {
  EXPECT_EQ(code_of("this is not json", 64), ErrorCode::kParseError);
  EXPECT_EQ(code_of("{\"a\":", 64), ErrorCode::kParseError);
  EXPECT_EQ(code_of("\"\xff\xfe\"", 64), ErrorCode::kParseError);  // not UTF-8
  EXPECT_EQ(code_of("", 64), ErrorCode::kParseError);
}

TEST(JsonParse, ReportsAnOverflowingNumberAsParseError) {
  EXPECT_EQ(code_of(R"({"x":1e999})", 64), ErrorCode::kParseError);
  EXPECT_EQ(code_of(R"({"x":-1e999})", 64), ErrorCode::kParseError);
  EXPECT_NO_THROW(parse_json(R"({"x":1e300})", 64));
}

}  // namespace
}  // namespace sph::protocol
