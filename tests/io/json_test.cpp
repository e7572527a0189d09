// The strict JSON reader every g4motion input goes through (io/json.hpp): duplicate keys are
// refused at the pointer of their second occurrence, nesting is bounded, and numbers out of the
// range of double name their field.
#include <gtest/gtest.h>

#include <string>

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

}  // namespace
