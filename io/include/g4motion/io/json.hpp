// Strict JSON reading for every g4motion input: parsing with a nesting limit and JSON-pointer
// locations, and the field readers the spec, motion-file and examples readers share. Every failure
// is an io::InputError naming the field by JSON pointer (RFC 6901).
#pragma once

#include <cstddef>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "g4motion/algebra/pose.hpp"
#include "g4motion/io/errors.hpp"

namespace g4motion::io {

using Json = nlohmann::json;

/// The deepest nesting of arrays and objects any reader accepts.
inline constexpr int kMaxJsonDepth = 64;

/// Parses JSON text. A syntax error is InputError("", "<syntax_prefix>: <parser message>"); nesting
/// deeper than kMaxJsonDepth, or a number outside the range of double, is an InputError at the
/// pointer of the value being read; a key that appears twice in one object is an InputError at the
/// pointer of its second occurrence ("duplicate key").
Json parse_json(const std::string& text, std::string_view syntax_prefix = "malformed JSON");

/// `key` escaped for use in a JSON pointer (~ → ~0, / → ~1).
std::string escape_pointer(const std::string& key);

/// A finite number at `pointer` ("expected a number" / "expected a finite number" otherwise).
double read_number(const Json& j, const std::string& pointer);
/// An array of exactly 3 finite numbers.
Vector3<double> read_vector3(const Json& j, const std::string& pointer);
/// An array of finite numbers; of exactly `expected` of them unless expected is 0.
std::vector<double> read_numbers(const Json& j, const std::string& pointer, std::size_t expected);
/// obj[key], or InputError(pointer/key, "missing").
const Json& require_field(const Json& obj, const char* key, const std::string& pointer);
/// InputError(pointer/key, "unknown field<detail>") for the first key of `obj` not in `allowed`.
void reject_unknown_fields(const Json& obj, const std::string& pointer,
                           std::initializer_list<std::string_view> allowed,
                           const std::string& detail);

/// The pointer of the first non-finite floating-point number in `j` (below `pointer`), or false.
bool find_non_finite(const Json& j, std::string& where, const std::string& pointer = "");

}  // namespace g4motion::io
