// The JSON guard (issue #19, defects 3 and 8): hostile JSON is refused with one short message
// naming the file and the place; the document itself never appears in a message.
#include <gtest/gtest.h>

#include <string>

#include "multiarm/core/error.hpp"
#include "multiarm/io/json_guard.hpp"
#include "support/test_support.hpp"

namespace multiarm::io {
namespace {

std::string guardError(const std::string& text, const JsonLimits& limits = {}) {
  try {
    checkJson(text, "t.json", limits);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(JsonGuard, ValidDocumentsPass) {
  const std::string doc = R"({"scene":"s","robots":[{"name":"a","joint_names":["x"],
      "points":[{"t":0,"positions":[0.5],"velocities":[0],"accelerations":[0]}]}],"report":{}})";
  EXPECT_EQ(guardError(doc), "no error");
  const nlohmann::json j = parseJson(doc, "t.json");
  EXPECT_EQ(j["robots"][0]["points"][0]["positions"][0].get<double>(), 0.5);
  EXPECT_EQ(guardError("[]"), "no error");
  EXPECT_EQ(guardError("{\"a\":{\"b\":1},\"c\":{\"b\":2}}"), "no error");  // equal keys in different objects
}

// Defect 3: 200 000 nested '[' used to overflow the stack in the error message (the document was
// dumped recursively). The guard stops at the cap, and its message is one short line.
TEST(JsonGuard, NestingDepthIsCappedAndTheMessageIsShort) {
  EXPECT_EQ(guardError(std::string(64, '[') + std::string(64, ']')), "no error");
  const std::string m = guardError(std::string(200000, '['));
  EXPECT_EQ(m, "t.json: nested deeper than 64 levels (the limit) under '[0][0][0][0][0][0][0][0]...'");
  const std::string objects = guardError("{\"robots\":[{\"points\":" + std::string(100, '[') + "}]}");
  EXPECT_NE(objects.find("under 'robots[0].points[0][0]"), std::string::npos) << objects;
  JsonLimits shallow;
  shallow.max_depth = 2;
  EXPECT_EQ(guardError("{\"a\":[1]}", shallow), "no error");
  EXPECT_EQ(guardError("{\"a\":[[1]]}", shallow), "t.json: nested deeper than 2 levels (the limit) under 'a[0]'");
}

TEST(JsonGuard, SyntaxErrorsAreCutShort) {
  const std::string m = guardError("{\"robots\": [1, 2,, 3]}");
  EXPECT_NE(m.find("t.json: not valid JSON: "), std::string::npos) << m;
  EXPECT_NE(m.find("line 1, column 18"), std::string::npos) << m;
  // An unterminated 10 MB string: nlohmann quotes the token read so far; the message stays short.
  const std::string long_token = guardError("[\"" + std::string(10'000'000, 'x'));
  EXPECT_NE(long_token.find("not valid JSON"), std::string::npos);
  EXPECT_LT(long_token.size(), 250u) << long_token.size();
  EXPECT_NE(guardError("").find("not valid JSON"), std::string::npos);
  EXPECT_NE(guardError(std::string("[1,\0 2]", 7)).find("not valid JSON"), std::string::npos);
  EXPECT_THROW(parseJson("[1,", "t.json"), Error);
}

TEST(JsonGuard, DuplicateKeysAreNamed) {
  EXPECT_EQ(guardError("{\"scene\":\"a\",\"status\":\"solved\",\"scene\":\"b\"}"),
            "t.json: duplicate key 'scene' in (root) (a JSON reader would keep one of them silently)");
  EXPECT_EQ(guardError("{\"robots\":[{\"name\":\"a\"},{\"name\":\"b\",\"name\":\"c\"}]}"),
            "t.json: duplicate key 'name' in 'robots[1]' (a JSON reader would keep one of them silently)");
}

TEST(JsonGuard, SizeIsCapped) {
  JsonLimits small;
  small.max_bytes = 10;
  EXPECT_EQ(guardError("[1,2,3,4,5]", small), "t.json: JSON file is larger than the limit of 10 bytes");
  EXPECT_EQ(guardError("[1,2,3,45]", small), "no error");
  small.max_bytes = std::size_t{1} << 20;
  try {
    readAndParseJson("/dev/zero", small);
    ADD_FAILURE() << "/dev/zero accepted";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "/dev/zero: JSON file is larger than the limit of 1 MiB");
  }
  const std::string dir = multiarm::test::sourcePath("environments");
  EXPECT_THROW(readJsonFile(dir), Error);
  EXPECT_EQ(JsonLimits{}.max_bytes, std::size_t{1} << 30);
}

TEST(JsonGuard, ShownValuesAreShort) {
  nlohmann::json deep = nlohmann::json::array();
  nlohmann::json* at = &deep;
  for (int i = 0; i < 1000; ++i) {
    at->push_back(nlohmann::json::array());
    at = &(*at)[0];
  }
  EXPECT_EQ(shownJson(deep), "an array of 1 element");
  EXPECT_EQ(shownJson(nlohmann::json::object({{"a", 1}, {"b", 2}})), "an object with 2 members");
  EXPECT_EQ(shownJson(nlohmann::json(std::string(100, 'x')), 5), "\"xxxxx\"...");
  EXPECT_EQ(shownJson(nlohmann::json(std::string("\xc3\xa9\xc3\xa9")), 3), "\"\xc3\xa9\xef\xbf\xbd\"...");
  EXPECT_EQ(shownJson(nlohmann::json(1.5)), "1.5");
  EXPECT_EQ(shownJson(nlohmann::json()), "null");
}

}  // namespace
}  // namespace multiarm::io
