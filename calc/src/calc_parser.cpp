// Tokenizer, parser and diagnostics of the calc language; the grammar is in calc_parser.hpp.
#include "g4motion/io/calc_parser.hpp"

#include <utility>

namespace g4motion::io::calc {
namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_name_start(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; }
bool is_name_char(char c) { return is_name_start(c) || is_digit(c); }
bool is_utf8_continuation(char c) { return (static_cast<unsigned char>(c) & 0xC0) == 0x80; }

// The whole (possibly multi-byte UTF-8) character starting at `pos`, for messages.
std::string character_at(std::string_view s, std::size_t pos) {
  std::size_t end = pos + 1;
  while (end < s.size() && is_utf8_continuation(s[end])) ++end;
  return std::string(s.substr(pos, end - pos));
}

std::string describe(const Token& t) {
  switch (t.kind) {
    case TokenKind::End:
      return "end of expression";
    case TokenKind::Number:
      return "number '" + t.text + "'";
    case TokenKind::Name:
      return "name '" + t.text + "'";
    default:
      return "'" + t.text + "'";
  }
}

class Parser {
 public:
  Parser(std::string_view source, std::vector<Token> tokens)
      : source_(source), tokens_(std::move(tokens)) {}

  Program program() {
    Program p;
    for (;;) {
      if (peek().kind == TokenKind::Semicolon) {  // empty statement
        ++i_;
        continue;
      }
      if (peek().kind == TokenKind::End) break;
      p.statements.push_back(statement());
      if (peek().kind == TokenKind::Semicolon) {
        ++i_;
        continue;
      }
      if (peek().kind != TokenKind::End) {
        throw CalcParseError(
            peek().pos, "unexpected " + describe(peek()) + " (statements are separated by ';')");
      }
    }
    if (p.statements.empty()) throw CalcParseError(peek().pos, "empty expression");
    return p;
  }

 private:
  const Token& peek(std::size_t ahead = 0) const {
    const std::size_t j = i_ + ahead;
    return j < tokens_.size() ? tokens_[j] : tokens_.back();
  }
  const Token& take() { return tokens_[i_ < tokens_.size() - 1 ? i_++ : i_]; }

  struct DepthGuard {
    explicit DepthGuard(Parser& p, std::size_t pos) : parser(p) {
      if (++parser.depth_ > kMaxDepth) {
        throw CalcParseError(pos, "expression nested too deeply (more than " +
                                      std::to_string(kMaxDepth) + " levels)");
      }
    }
    ~DepthGuard() { --parser.depth_; }
    DepthGuard(const DepthGuard&) = delete;
    DepthGuard& operator=(const DepthGuard&) = delete;
    Parser& parser;
  };

  Statement statement() {
    Statement s;
    if (peek().kind == TokenKind::Name && peek(1).kind == TokenKind::Assign) {
      s.target = peek().text;
      s.target_pos = peek().pos;
      i_ += 2;
    }
    s.expr = expr();
    if (peek().kind == TokenKind::Assign) {
      throw CalcParseError(peek().pos,
                           "unexpected '=' (only 'name = expr' at the start of a "
                           "statement assigns)");
    }
    return s;
  }

  Node expr() {
    DepthGuard guard(*this, peek().pos);
    Node first = term();
    if (peek().kind != TokenKind::Plus && peek().kind != TokenKind::Minus) return first;
    Node sum{NodeKind::Sum, first.pos, "", {}, {'+'}, {first.pos}};
    sum.children.push_back(std::move(first));
    while (peek().kind == TokenKind::Plus || peek().kind == TokenKind::Minus) {
      const Token& op = take();
      sum.ops.push_back(op.text[0]);
      sum.op_pos.push_back(op.pos);
      sum.children.push_back(term());
    }
    return sum;
  }

  Node term() {
    Node first = unary();
    if (peek().kind != TokenKind::Star && peek().kind != TokenKind::Slash) return first;
    Node product{NodeKind::Product, first.pos, "", {}, {'*'}, {first.pos}};
    product.children.push_back(std::move(first));
    while (peek().kind == TokenKind::Star || peek().kind == TokenKind::Slash) {
      const Token& op = take();
      product.ops.push_back(op.text[0]);
      product.op_pos.push_back(op.pos);
      product.children.push_back(unary());
    }
    return product;
  }

  Node unary() {
    if (peek().kind == TokenKind::Minus) {
      const std::size_t pos = take().pos;
      DepthGuard guard(*this, pos);
      Node n{NodeKind::Negate, pos, "", {}, {}, {}};
      n.children.push_back(unary());
      return n;
    }
    return power();
  }

  Node exponent() {
    if (peek().kind == TokenKind::Minus) {
      const std::size_t pos = take().pos;
      DepthGuard guard(*this, pos);
      Node n{NodeKind::Negate, pos, "", {}, {}, {}};
      n.children.push_back(exponent());
      return n;
    }
    return power();
  }

  Node power() {
    Node base = primary();
    if (peek().kind != TokenKind::Caret) return base;
    const std::size_t pos = take().pos;
    DepthGuard guard(*this, pos);
    Node n{NodeKind::Power, pos, "", {}, {}, {}};
    n.children.push_back(std::move(base));
    n.children.push_back(exponent());
    return n;
  }

  Node primary() {
    const Token& t = peek();
    switch (t.kind) {
      case TokenKind::Number: {
        ++i_;
        return Node{NodeKind::Number, t.pos, t.text, {}, {}, {}};
      }
      case TokenKind::Name: {
        ++i_;
        if (peek().kind != TokenKind::LParen)
          return Node{NodeKind::Name, t.pos, t.text, {}, {}, {}};
        const std::size_t open = take().pos;
        Node call{NodeKind::Call, t.pos, t.text, {}, {}, {}};
        if (peek().kind == TokenKind::RParen) {
          ++i_;
          return call;
        }
        for (;;) {
          call.children.push_back(expr());
          if (peek().kind == TokenKind::Comma) {
            ++i_;
            continue;
          }
          if (peek().kind == TokenKind::RParen) {
            ++i_;
            return call;
          }
          throw CalcParseError(peek().pos, "expected ',' or ')' in the arguments of '" + t.text +
                                               "' (opened at " + where(open) + "), found " +
                                               describe(peek()));
        }
      }
      case TokenKind::LParen: {
        const std::size_t open = take().pos;
        Node inner = expr();
        if (peek().kind != TokenKind::RParen) {
          throw CalcParseError(peek().pos, "expected ')' to close the '(' at " + where(open) +
                                               ", found " + describe(peek()));
        }
        ++i_;
        return inner;
      }
      case TokenKind::End:
        throw CalcParseError(t.pos,
                             "unexpected end of expression (expected a number, name or '(')");
      default:
        throw CalcParseError(t.pos,
                             "unexpected " + describe(t) + " (expected a number, name or '(')");
    }
  }

  std::string where(std::size_t pos) const;

  std::string_view source_;
  std::vector<Token> tokens_;
  std::size_t i_ = 0;
  int depth_ = 0;
};

// Line number, column (in characters, 1-based) and the extent of the line containing `pos`.
struct Location {
  std::size_t line = 1, column = 1, line_begin = 0, line_end = 0;
};

Location locate(std::string_view s, std::size_t pos) {
  Location loc;
  if (pos > s.size()) pos = s.size();
  for (std::size_t i = 0; i < pos; ++i) {
    if (s[i] == '\n') {
      ++loc.line;
      loc.line_begin = i + 1;
    }
  }
  for (std::size_t i = loc.line_begin; i < pos; ++i) {
    if (!is_utf8_continuation(s[i])) ++loc.column;
  }
  loc.line_end = s.find('\n', loc.line_begin);
  if (loc.line_end == std::string_view::npos) loc.line_end = s.size();
  return loc;
}

std::string Parser::where(std::size_t pos) const {
  const Location loc = locate(source_, pos);
  std::string s;
  if (source_.find('\n') != std::string_view::npos) s = "line " + std::to_string(loc.line) + ", ";
  return s + "column " + std::to_string(loc.column);
}

}  // namespace

std::vector<Token> tokenize(std::string_view s) {
  std::vector<Token> out;
  std::size_t i = 0;
  while (i < s.size()) {
    const char c = s[i];
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      ++i;
      continue;
    }
    const std::size_t start = i;
    if (is_digit(c)) {
      while (i < s.size() && is_digit(s[i])) ++i;
      if (i < s.size() && s[i] == '.') {
        ++i;
        if (i >= s.size() || !is_digit(s[i])) {
          throw CalcParseError(i, "expected a digit after the decimal point");
        }
        while (i < s.size() && is_digit(s[i])) ++i;
      }
      if (i < s.size() && (s[i] == '.' || is_name_start(s[i]))) {
        throw CalcParseError(i, "unexpected '" + character_at(s, i) + "' after the number '" +
                                    std::string(s.substr(start, i - start)) +
                                    "' (use '*' to multiply; exponents are written with '^')");
      }
      out.push_back({TokenKind::Number, std::string(s.substr(start, i - start)), start});
      continue;
    }
    if (c == '.') throw CalcParseError(i, "a number must start with a digit (write 0.5, not .5)");
    if (is_name_start(c)) {
      while (i < s.size() && is_name_char(s[i])) ++i;
      out.push_back({TokenKind::Name, std::string(s.substr(start, i - start)), start});
      continue;
    }
    TokenKind kind;
    switch (c) {
      case '+':
        kind = TokenKind::Plus;
        break;
      case '-':
        kind = TokenKind::Minus;
        break;
      case '*':
        kind = TokenKind::Star;
        break;
      case '/':
        kind = TokenKind::Slash;
        break;
      case '^':
        kind = TokenKind::Caret;
        break;
      case '(':
        kind = TokenKind::LParen;
        break;
      case ')':
        kind = TokenKind::RParen;
        break;
      case ',':
        kind = TokenKind::Comma;
        break;
      case ';':
        kind = TokenKind::Semicolon;
        break;
      case '=':
        kind = TokenKind::Assign;
        break;
      default: {
        const std::string ch = character_at(s, i);
        std::string hint;
        if (ch == "\xCE\xB5") hint = " (write eps for \xCE\xB5)";
        if (ch == "\xCF\x89") hint = " (write w or e0123 for \xCF\x89)";
        if (ch == "\xC2\xB7") hint = " (write inner(x, y))";
        if (ch == "\xE2\x88\xA7") hint = " (write outer(x, y))";
        throw CalcParseError(i, "unexpected character '" + ch + "'" + hint);
      }
    }
    ++i;
    out.push_back({kind, std::string(1, c), start});
  }
  out.push_back({TokenKind::End, "", s.size()});
  return out;
}

Program parse(std::string_view source) { return Parser(source, tokenize(source)).program(); }

std::string to_sexpr(const Node& n) {
  // Built by appending (GCC 12 warns spuriously about "literal" + std::string&&).
  std::string s;
  switch (n.kind) {
    case NodeKind::Number:
    case NodeKind::Name:
      s += n.text;
      break;
    case NodeKind::Negate:
      s += "(-";
      s += to_sexpr(n.children[0]);
      s += ')';
      break;
    case NodeKind::Power:
      s += '(';
      s += to_sexpr(n.children[0]);
      s += '^';
      s += to_sexpr(n.children[1]);
      s += ')';
      break;
    case NodeKind::Sum:
    case NodeKind::Product:
      s += '(';
      s += to_sexpr(n.children[0]);
      for (std::size_t k = 1; k < n.children.size(); ++k) {
        s += ' ';
        s += n.ops[k];
        s += ' ';
        s += to_sexpr(n.children[k]);
      }
      s += ')';
      break;
    case NodeKind::Call:
      s += n.text;
      s += '(';
      for (std::size_t k = 0; k < n.children.size(); ++k) {
        if (k) s += ", ";
        s += to_sexpr(n.children[k]);
      }
      s += ')';
      break;
  }
  return s;
}

std::string format_diagnostic(std::string_view source, std::size_t pos, std::string_view message) {
  const Location loc = locate(source, pos);
  std::string out = "error at ";
  if (source.find('\n') != std::string_view::npos) out += "line " + std::to_string(loc.line) + ", ";
  out += "column " + std::to_string(loc.column) + ": ";
  out += message;
  out += "\n  ";
  out += source.substr(loc.line_begin, loc.line_end - loc.line_begin);
  out += "\n  ";
  // Keep tabs so that the caret lines up with the character above it.
  for (std::size_t i = loc.line_begin; i < pos && i < loc.line_end; ++i) {
    if (is_utf8_continuation(source[i])) continue;
    out += source[i] == '\t' ? '\t' : ' ';
  }
  out += "^\n";
  return out;
}

}  // namespace g4motion::io::calc
