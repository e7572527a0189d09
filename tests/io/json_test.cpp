// The strict JSON reader every g4motion input goes through (io/json.hpp): duplicate keys are
// refused at the pointer of their second occurrence, nesting is bounded, and numbers out of the
// range of double name their field.
#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "g4motion/io/json.hpp"

namespace {

using g4motion::io::InputError;
using g4motion::io::parse_json;

// The pointer of the InputError parse_json throws on `text` ("<none>" if it parses).
std::string error_pointer(const std::string& text) {
  try {
    (void)parse_json(text);
  } catch (const InputError& e) {
    return e.pointer();
  }
  return "<none>";
}

TEST(ParseJson, DuplicateKeysAreRefusedWhereverTheyAre) {
  EXPECT_EQ(error_pointer(R"({"a": 1, "a": 1})"), "/a");
  EXPECT_EQ(error_pointer(R"({"a": 1, "b": 2, "a": 3})"), "/a");
  EXPECT_EQ(error_pointer(
                R"({"poses": [{"t": 0}, {"t": 1, "velocity": [1, 2, 3], "velocity": [0, 0, 0]}]})"),
            "/poses/1/velocity");
  EXPECT_EQ(error_pointer(R"({"x": {"y": {"z": [1, {"k": 1, "k": {}}]}}})"), "/x/y/z/1/k");
  // The pointer escapes the key (RFC 6901).
  EXPECT_EQ(error_pointer(R"({"a/b~c": 1, "a/b~c": 2})"), "/a~1b~0c");
  // An object value ends its own keys: the same key in sibling or nested objects is fine.
  EXPECT_EQ(error_pointer(R"([{"a": 1}, {"a": 2}])"), "<none>");
  EXPECT_EQ(error_pointer(R"({"a": {"a": {"a": 1}}, "b": {"a": 2}})"), "<none>");
  // Keys differing only in case or escapes that decode to different strings are different keys;
  // escapes that decode to the same string are the same key.
  EXPECT_EQ(error_pointer(R"({"a": 1, "A": 2})"), "<none>");
  EXPECT_EQ(error_pointer(R"({"a": 1, "\u0061": 2})"), "/a");
}

TEST(ParseJson, DuplicateKeyMessageNamesTheKey) {
  try {
    (void)parse_json(R"({"degree": 4, "degree": 5})");
    FAIL() << "a duplicate key was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.status(), g4motion::io::ExitStatus::invalid_input);
    EXPECT_NE(std::string(e.what()).find("/degree: duplicate key \"degree\""), std::string::npos)
        << e.what();
  }
}

TEST(ParseJson, DepthAndRangeAreChecked) {
  std::string deep;
  for (int i = 0; i <= g4motion::io::kMaxJsonDepth; ++i) deep += "[";
  EXPECT_NE(error_pointer(deep), "<none>");
  std::string ok;
  for (int i = 0; i < g4motion::io::kMaxJsonDepth; ++i) ok += "[";
  for (int i = 0; i < g4motion::io::kMaxJsonDepth; ++i) ok += "]";
  EXPECT_EQ(error_pointer(ok), "<none>");
  EXPECT_EQ(error_pointer(R"({"p": [0, 1e999]})"), "/p/1");
}

TEST(ParseJson, TheDepthLimitIsExactOnBalancedDocuments) {
  // Balanced documents, so that only the nesting can refuse them: arrays and objects of exactly
  // kMaxJsonDepth levels (the innermost holding a value) read back whole; one level more is the
  // depth error at the pointer of the container that opens the extra level.
  const int limit = g4motion::io::kMaxJsonDepth;
  const auto arrays = [](int depth) {
    return std::string(depth, '[') + "1" + std::string(depth, ']');
  };
  const auto objects = [](int depth) {
    std::string text;
    for (int i = 0; i < depth; ++i) text += "{\"k\": ";
    return text + "1" + std::string(depth, '}');
  };
  const g4motion::io::Json a = parse_json(arrays(limit));
  const g4motion::io::Json o = parse_json(objects(limit));
  const g4motion::io::Json* inner = &a;
  for (int i = 1; i < limit; ++i) inner = &(*inner)[0];
  EXPECT_EQ(*inner, g4motion::io::Json::array({1}));
  inner = &o;
  for (int i = 1; i < limit; ++i) inner = &(*inner)["k"];
  EXPECT_EQ((*inner)["k"], 1);
  std::string array_pointer, object_pointer;
  for (int i = 0; i < limit; ++i) array_pointer += "/0", object_pointer += "/k";
  for (const auto& [text, pointer] : {std::pair{arrays(limit + 1), array_pointer},
                                      std::pair{objects(limit + 1), object_pointer}}) {
    try {
      (void)parse_json(text);
      ADD_FAILURE() << "a document nested " << limit + 1 << " levels deep was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.pointer(), pointer);
      EXPECT_NE(
          std::string(e.what()).find("nested more than " + std::to_string(limit) + " levels deep"),
          std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
