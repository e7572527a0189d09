// Tokenizer and recursive-descent parser of the calc language (`g4motion calc`;
// "g4motion calc"). Syntax only; names are resolved by the evaluator (calc.hpp).
//
// Grammar (whitespace is ignored between tokens):
//   program    := statement (';' statement)*          empty statements are skipped
//   statement  := NAME '=' expr | expr
//   expr       := term (('+' | '-') term)*            left-associative
//   term       := unary (('*' | '/') unary)*          left-associative
//   unary      := '-' unary | power
//   power      := primary ('^' exponent)?             right-associative
//   exponent   := '-' exponent | power                so a^-1 parses (and is rejected when
//                                                     evaluated)
//   primary    := NUMBER | NAME | NAME '(' expr (',' expr)* ')' | NAME '(' ')' | '(' expr ')'
//   NUMBER     := digits ('.' digits)?                read as an exact rational: 0.1 is 1/10
//   NAME       := [A-Za-z_][A-Za-z0-9_]*
// Unary minus binds looser than '^' (as in mathematics, -e1^2 is -(e1^2) = -1) and tighter than
// '*' and '/'. Chains of '+'/'-' and of '*'/'/' are stored flat (one node, many operands), so a
// long sum does not make a deep tree; nesting (parentheses, unary minus, '^') is limited to
// kMaxDepth levels so that pathological input cannot overflow the stack.
//
// The parser is purely syntactic: names and functions are resolved, and arities checked, by the
// evaluator (calc.hpp, evaluate_calc).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "g4motion/io/errors.hpp"

namespace g4motion::io {

/// A malformed calc expression (tokenizer or parser): "malformed expression" in the messages of
/// `g4motion calc`. position() is the byte offset of the offending character.
class CalcParseError : public SourceError {
 public:
  using SourceError::SourceError;
};

}  // namespace g4motion::io

namespace g4motion::io::calc {

/// Maximum nesting depth of parentheses, unary minus and '^' accepted by the parser.
inline constexpr int kMaxDepth = 256;

enum class TokenKind {
  Number,
  Name,
  Plus,
  Minus,
  Star,
  Slash,
  Caret,
  LParen,
  RParen,
  Comma,
  Semicolon,
  Assign,
  End
};

struct Token {
  TokenKind kind;
  std::string text;  // the characters of the token ("" for End)
  std::size_t pos;   // byte offset of its first character
};

/// Splits `source` into tokens, the last being End (pos = source.size()). Throws CalcParseError at
/// the first character that cannot start a token.
std::vector<Token> tokenize(std::string_view source);

enum class NodeKind {
  Number,   // text = the literal
  Name,     // text = the name
  Negate,   // children[0]
  Sum,      // children combined by ops[i] in {'+','-'} (ops[0] == '+'), left to right
  Product,  // children combined by ops[i] in {'*','/'} (ops[0] == '*'), left to right
  Power,    // children[0] ^ children[1]
  Call,     // text = function name, children = arguments
};

struct Node {
  NodeKind kind;
  std::size_t pos;  // offset of the token that best identifies the node (operator, name, '(')
  std::string text;
  std::vector<Node> children;
  std::vector<char> ops;            // Sum / Product only, one per child
  std::vector<std::size_t> op_pos;  // Sum / Product only: offset of each operator (child 0: pos)
};

struct Statement {
  std::optional<std::string> target;  // set for `name = expr`
  std::size_t target_pos = 0;
  Node expr;
};

struct Program {
  std::vector<Statement> statements;  // at least one
};

/// Parses a whole program. Throws CalcParseError (with the offset of the offending character).
Program parse(std::string_view source);

/// Renders `node` as a fully parenthesized string, e.g. "(-(e1^2))"; for tests and debugging.
std::string to_sexpr(const Node& node);

/// A diagnostic for an error at byte offset `pos` of `source`: a header line with the line and
/// column (counted in characters, 1-based), the offending source line, and a caret under the
/// column. Ends with a newline.
std::string format_diagnostic(std::string_view source, std::size_t pos, std::string_view message);

}  // namespace g4motion::io::calc
