// OpenSCAD's exported CSG tree (`openscad -o model.csg model.scad`), as written by OpenSCAD 2021.01
// and later (a superset: named or positional arguments, any argument order, missing defaults).
// Grammar and node semantics: docs/scene-format.md, "OpenSCAD import".
//
//   file      = { statement }                         top level = implicit union
//   statement = { "%" | "#" | "!" | "*" } node        "%" and "*" subtrees are not geometry
//   node      = ident "(" [ arg { "," arg } ] ")" ( ";" | "{" { statement } "}" )
//   arg       = [ name "=" ] value                    name = ident | "$" ident
//   value     = number | true | false | undef | string | "[" [ value { "," value } ] "]"
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "scene.hpp"
#include "scene_build.hpp"

namespace qtrace::scene {
namespace {

using detail::DraftNode;

// ---- Lexer ------------------------------------------------------------------------------------------
enum class Tok { End, Ident, Dollar, Number, String, Punct };

struct Token {
  Tok kind = Tok::End;
  std::string text;  // identifier / $name (without '$') / string contents / punctuation
  double number = 0.0;
  int line = 0, col = 0;
};

class Lexer {
 public:
  Lexer(std::string_view text, const std::string& file) : s_(text), file_(file) {}

  Token next() {
    skip_space_and_comments();
    Token t;
    t.line = line_;
    t.col = col_;
    if (pos_ >= s_.size()) return t;
    const char c = s_[pos_];
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      t.kind = Tok::Ident;
      t.text = ident();
      if (t.text == "inf" || t.text == "nan") {
        t.kind = Tok::Number;
        t.number = t.text == "inf" ? HUGE_VAL : std::nan("");
      }
      return t;
    }
    if (c == '$') {
      advance();
      if (pos_ >= s_.size() || !(std::isalpha(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_')) {
        fail(t, "expected a name after '$'");
      }
      t.kind = Tok::Dollar;
      t.text = ident();
      return t;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.' ||
        (c == '-' && pos_ + 1 < s_.size() &&
         (std::isdigit(static_cast<unsigned char>(s_[pos_ + 1])) || s_[pos_ + 1] == '.' || s_[pos_ + 1] == 'i' ||
          s_[pos_ + 1] == 'n'))) {
      t.kind = Tok::Number;
      t.number = number(t);
      return t;
    }
    if (c == '"') {
      t.kind = Tok::String;
      t.text = string(t);
      return t;
    }
    if (std::string_view("(){}[],;=%#!*").find(c) != std::string_view::npos) {
      t.kind = Tok::Punct;
      t.text = std::string(1, c);
      advance();
      return t;
    }
    fail(t, fmt::format("unexpected {}", detail::describe_character(s_.substr(pos_))));
  }

  [[noreturn]] void fail(const Token& at, std::string_view message) const {
    throw_input_error(SourceLoc{file_, at.line, at.col}, message);
  }

 private:
  std::string_view s_;
  const std::string& file_;
  std::size_t pos_ = 0;
  int line_ = 1, col_ = 1;

  void advance() { detail::advance_position(s_[pos_++], line_, col_); }

  void skip_space_and_comments() {
    for (;;) {
      while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) advance();
      if (s_.substr(pos_, 2) == "//") {
        while (pos_ < s_.size() && s_[pos_] != '\n') advance();
      } else if (s_.substr(pos_, 2) == "/*") {
        Token start;
        start.line = line_;
        start.col = col_;
        advance();
        advance();
        while (pos_ < s_.size() && s_.substr(pos_, 2) != "*/") advance();
        if (pos_ >= s_.size()) fail(start, "unterminated /* comment");
        advance();
        advance();
      } else {
        return;
      }
    }
  }

  std::string ident() {
    const std::size_t start = pos_;
    while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_')) advance();
    return std::string(s_.substr(start, pos_ - start));
  }

  double number(const Token& t) {
    const std::size_t start = pos_;
    if (s_[pos_] == '-') advance();
    if (pos_ < s_.size() && std::isalpha(static_cast<unsigned char>(s_[pos_]))) {
      const std::string word = ident();
      if (word == "inf") return -HUGE_VAL;
      if (word == "nan") return std::nan("");
      fail(t, fmt::format("invalid number {}", detail::quote("-" + word)));
    }
    auto digits = [&] {
      std::size_t n = 0;
      while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) {
        advance();
        ++n;
      }
      return n;
    };
    std::size_t n = digits();
    if (pos_ < s_.size() && s_[pos_] == '.') {
      advance();
      n += digits();
    }
    if (n == 0) fail(t, "invalid number");
    if (pos_ < s_.size() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
      advance();
      if (pos_ < s_.size() && (s_[pos_] == '+' || s_[pos_] == '-')) advance();
      if (digits() == 0) fail(t, "invalid number: expected digits in the exponent");
    }
    // The grammar is checked; parse_decimal reads the value or rejects one a double cannot hold
    // (0.<400 zeros>1 is too small, not infinite).
    return detail::parse_decimal(s_.substr(start, pos_ - start), SourceLoc{file_, t.line, t.col}, {});
  }

  std::string string(const Token& t) {
    advance();  // '"'
    std::string out;
    for (;;) {
      if (pos_ >= s_.size()) fail(t, "unterminated string");
      const char c = s_[pos_];
      if (c == '"') {
        advance();
        return out;
      }
      if (c == '\\' && pos_ + 1 < s_.size()) {
        advance();
        const char e = s_[pos_];
        out += e == 'n' ? '\n' : e == 't' ? '\t' : e == 'r' ? '\r' : e;
        advance();
        continue;
      }
      out += c;
      advance();
    }
  }
};

// ---- Syntax tree ------------------------------------------------------------------------------------
struct CsgValue {
  enum class Type { Number, Bool, Undef, String, Vector } type = Type::Undef;
  double number = 0.0;
  bool boolean = false;
  std::string text;
  std::vector<CsgValue> items;
  int line = 0, col = 0;
};

struct CsgArg {
  std::string name;  // "" for a positional argument; "$fn" style names keep their '$'
  CsgValue value;
};

struct CsgNode {
  std::string name;
  int line = 0, col = 0;
  std::vector<CsgArg> args;
  std::vector<CsgNode> children;
  bool disabled = false;  // "%" (background) or "*" (disabled): not geometry
};

class Parser {
 public:
  Parser(std::string_view text, const std::string& file) : lex_(text, file) { tok_ = lex_.next(); }

  std::vector<CsgNode> file() {
    std::vector<CsgNode> nodes;
    while (tok_.kind != Tok::End) nodes.push_back(statement(1));
    return nodes;
  }

 private:
  Lexer lex_;
  Token tok_;
  int values_ = 0;  // statements and values read so far (kMaxValues)

  // Counted before the statement or value is built: a huge flat file stops here, with little
  // memory spent.
  void count() {
    if (++values_ > kMaxValues) {
      lex_.fail(tok_, fmt::format("more than {} statements and values in the file (the limit: {} per node at the "
                                  "{}-node limit)",
                                  kMaxValues, kMaxValues / kMaxNodes, kMaxNodes));
    }
  }

  void next() { tok_ = lex_.next(); }
  bool is(std::string_view punct) const { return tok_.kind == Tok::Punct && tok_.text == punct; }
  std::string describe() const {
    switch (tok_.kind) {
      case Tok::End: return "end of file";
      case Tok::Ident: return detail::quote(tok_.text);
      case Tok::Dollar: return detail::quote("$" + tok_.text);
      case Tok::Number: return "a number";
      case Tok::String: return "a string";
      case Tok::Punct: return fmt::format("'{}'", tok_.text);
    }
    return "?";
  }
  void expect(std::string_view punct, std::string_view context) {
    if (!is(punct)) lex_.fail(tok_, fmt::format("expected '{}' {}, found {}", punct, context, describe()));
    next();
  }

  CsgNode statement(int depth) {
    count();
    bool disabled = false;
    while (is("%") || is("#") || is("!") || is("*")) {
      disabled = disabled || is("%") || is("*");
      next();
    }
    if (tok_.kind != Tok::Ident) lex_.fail(tok_, fmt::format("expected a node name, found {}", describe()));
    CsgNode node;
    node.name = tok_.text;
    node.line = tok_.line;
    node.col = tok_.col;
    node.disabled = disabled;
    next();
    expect("(", fmt::format("after {}", detail::quote(node.name)));
    if (!is(")")) {
      for (;;) {
        node.args.push_back(arg());
        if (is(",")) {
          next();
          continue;
        }
        break;
      }
    }
    expect(")", fmt::format("to close the arguments of {}", detail::quote(node.name)));
    if (is(";")) {
      next();
      return node;
    }
    if (!is("{")) lex_.fail(tok_, fmt::format("expected ';' or '{{' after {}(...), found {}", detail::quote(node.name), describe()));
    // Checked before recursing: the stack never grows past kMaxDepth statement frames.
    if (depth >= kMaxDepth) {
      lex_.fail(tok_, fmt::format("nodes nested deeper than {} levels (the limit)", kMaxDepth));
    }
    next();
    while (!is("}")) {
      if (tok_.kind == Tok::End) {
        lex_.fail(tok_, fmt::format("unexpected end of file: {} at line {} is not closed by '}}'", detail::quote(node.name),
                                    node.line));
      }
      node.children.push_back(statement(depth + 1));
    }
    next();
    return node;
  }

  CsgArg arg() {
    CsgArg a;
    if (tok_.kind == Tok::Ident || tok_.kind == Tok::Dollar) {
      const Token name = tok_;
      if (name.kind == Tok::Ident && (name.text == "true" || name.text == "false" || name.text == "undef")) {
        a.value = value(0);
        return a;
      }
      next();
      expect("=", fmt::format("after the argument name {}", detail::quote((name.kind == Tok::Dollar ? "$" : "") + name.text)));
      a.name = (name.kind == Tok::Dollar ? "$" : "") + name.text;
    }
    a.value = value(0);
    return a;
  }

  CsgValue value(int depth) {
    count();
    CsgValue v;
    v.line = tok_.line;
    v.col = tok_.col;
    if (tok_.kind == Tok::Number) {
      v.type = CsgValue::Type::Number;
      v.number = tok_.number;
      next();
    } else if (tok_.kind == Tok::String) {
      v.type = CsgValue::Type::String;
      v.text = tok_.text;
      next();
    } else if (tok_.kind == Tok::Ident && (tok_.text == "true" || tok_.text == "false")) {
      v.type = CsgValue::Type::Bool;
      v.boolean = tok_.text == "true";
      next();
    } else if (tok_.kind == Tok::Ident && tok_.text == "undef") {
      v.type = CsgValue::Type::Undef;
      next();
    } else if (is("[")) {
      if (depth >= 16) lex_.fail(tok_, "vectors nested deeper than 16 levels");
      v.type = CsgValue::Type::Vector;
      next();
      if (!is("]")) {
        for (;;) {
          if (v.items.size() >= static_cast<std::size_t>(kMaxArrayElements)) {
            lex_.fail(tok_, fmt::format("a vector of more than {} elements (the limit; qtrace's OpenSCAD nodes take at "
                                        "most 4)",
                                        kMaxArrayElements));
          }
          v.items.push_back(value(depth + 1));
          if (is(",")) {
            next();
            continue;
          }
          break;
        }
      }
      expect("]", "to close the vector");
    } else {
      lex_.fail(tok_, fmt::format("expected a value, found {}", describe()));
    }
    return v;
  }
};

// ---- Conversion to the scene tree ------------------------------------------------------------------
constexpr std::string_view kSupported =
    "group, union, difference, intersection, multmatrix, cube, sphere, cylinder, color, render, "
    "and minkowski with a sphere";

class Converter {
 public:
  explicit Converter(const std::string& file) : file_(file) {}

  Scene convert(std::vector<CsgNode>& top) {
    std::vector<DraftNode> parts;
    for (CsgNode& n : top) {
      if (auto d = node(n, "", 1)) parts.push_back(std::move(*d));
    }
    if (parts.empty()) {
      throw_input_error(SourceLoc{file_, 1, 1},
                        "the file holds no geometry (it is empty, or every object is disabled with % or *)");
    }
    DraftNode root;
    if (parts.size() == 1) {
      root = std::move(parts.front());
    } else {
      root.node.kind = NodeKind::union_;
      root.node.loc = parts.front().node.loc;
      root.node.where.assign(1, '/');  // (not = "/": GCC 12 warns falsely, -Wrestrict)
      counter_.add(root.node);
      root.children = std::move(parts);
    }
    Scene scene;
    scene.source_file = file_;
    detail::finalize(std::move(root), scene);
    scene.world_up = glm::dvec3(0.0, 0.0, 1.0);
    detail::check_precision(scene);
    return scene;
  }

 private:
  const std::string& file_;
  detail::NodeCounter counter_;

  SourceLoc loc(int line, int col) const { return {file_, line, col}; }
  [[noreturn]] void fail(const CsgNode& n, std::string_view message, const std::string& where) const {
    throw_input_error(loc(n.line, n.col), message, detail::shorten_path(where));
  }
  [[noreturn]] void fail(const CsgValue& v, std::string_view message, const std::string& where) const {
    throw_input_error(loc(v.line, v.col), message, detail::shorten_path(where));
  }

  // The argument called `name`, or positional argument `position` (-1: none).
  static const CsgValue* find(const CsgNode& n, std::string_view name, int position = -1) {
    for (const CsgArg& a : n.args)
      if (a.name == name) return &a.value;
    int index = 0;
    for (const CsgArg& a : n.args) {
      if (!a.name.empty()) continue;
      if (index++ == position) return &a.value;
    }
    return nullptr;
  }

  double number(const CsgNode& n, const CsgValue& v, std::string_view name, const std::string& where) const {
    if (v.type != CsgValue::Type::Number) fail(v, fmt::format("{}: \"{}\" must be a number", n.name, name), where);
    if (!std::isfinite(v.number)) fail(v, fmt::format("{}: \"{}\" is {}; numbers must be finite", n.name, name, v.number), where);
    if (!(std::abs(v.number) <= kMaxMagnitude)) {
      fail(v, fmt::format("{}: \"{}\" = {} is out of range (numbers must lie within +-{:g})", n.name, name, v.number,
                          kMaxMagnitude),
           where);
    }
    return v.number;
  }

  double number_or(const CsgNode& n, std::string_view name, double fallback, const std::string& where) const {
    const CsgValue* v = find(n, name);
    if (!v || v->type == CsgValue::Type::Undef) return fallback;
    return number(n, *v, name, where);
  }

  bool boolean_or(const CsgNode& n, std::string_view name, bool fallback, const std::string& where) const {
    const CsgValue* v = find(n, name);
    if (!v || v->type == CsgValue::Type::Undef) return fallback;
    if (v->type != CsgValue::Type::Bool) fail(*v, fmt::format("{}: \"{}\" must be true or false", n.name, name), where);
    return v->boolean;
  }

  std::vector<double> vector(const CsgNode& n, const CsgValue& v, std::string_view name, std::size_t size,
                             const std::string& where) const {
    if (v.type != CsgValue::Type::Vector || v.items.size() != size) {
      fail(v, fmt::format("{}: \"{}\" must be a vector of {} numbers", n.name, name, size), where);
    }
    std::vector<double> out;
    for (const CsgValue& item : v.items) out.push_back(number(n, item, name, where));
    return out;
  }

  void positive(const CsgNode& n, double x, std::string_view name, const std::string& where) const {
    if (!(x > 0.0)) fail(n, fmt::format("{}: \"{}\" must be > 0 (got {})", n.name, name, x), where);
  }

  // OpenSCAD ignores the children of a primitive with a warning; dropping them silently would
  // hide a mistake in the file, so it is an error here, at the first child.
  void no_children(const CsgNode& n, const std::string& where) const {
    if (n.children.empty()) return;
    const CsgNode& c = n.children.front();
    fail(c, fmt::format("{} cannot have children: OpenSCAD ignores them (with a warning), so {} here would be dropped",
                        n.name, detail::quote(c.name)),
         where + "/" + c.name);
  }

  double sphere_radius(const CsgNode& n, const std::string& where) const {
    double r = number_or(n, "r", std::nan(""), where);
    if (std::isnan(r)) r = 0.5 * number_or(n, "d", 2.0, where);
    positive(n, r, "r", where);
    return r;
  }

  // Converts the children of n, dropping those without geometry.
  std::vector<DraftNode> children(CsgNode& n, const std::string& where, int depth) {
    std::vector<DraftNode> out;
    for (CsgNode& c : n.children) {
      if (auto d = node(c, where, depth + 1)) out.push_back(std::move(*d));
    }
    return out;
  }

  DraftNode make(NodeKind kind, const CsgNode& n, const std::string& where) {
    DraftNode d;
    d.node.kind = kind;
    d.node.loc = loc(n.line, n.col);
    d.node.where = where;
    counter_.add(d.node);
    return d;
  }

  // The union of parts as one node: the part itself when there is one.
  std::optional<DraftNode> group(std::vector<DraftNode>&& parts, const CsgNode& n, const std::string& where) {
    if (parts.empty()) return std::nullopt;
    if (parts.size() == 1) return std::move(parts.front());
    DraftNode u = make(NodeKind::union_, n, where);
    u.children = std::move(parts);
    return u;
  }

  // A transform above the union of parts.
  DraftNode wrap(NodeKind kind, const PointTransform& xf, std::vector<DraftNode>&& parts, const CsgNode& n,
                 const std::string& where) {
    DraftNode t = make(kind, n, where);
    t.node.xf = xf;
    t.children = std::move(parts);
    return t;
  }

  std::optional<DraftNode> node(CsgNode& n, const std::string& parent_where, int depth) {
    if (n.disabled) return std::nullopt;
    const std::string where = parent_where + "/" + n.name;
    if (depth > kMaxDepth) fail(n, fmt::format("nodes nested deeper than {} levels (the limit)", kMaxDepth), where);
    const std::string& name = n.name;

    if (name == "group" || name == "union" || name == "render") return group(children(n, where, depth), n, where);

    if (name == "color") {
      const CsgValue* c = find(n, "c", 0);
      std::optional<glm::dvec3> rgb;
      if (c) {
        if (c->type != CsgValue::Type::Vector || (c->items.size() != 3 && c->items.size() != 4)) {
          fail(*c, "color: expected [r, g, b] or [r, g, b, a]", where);
        }
        glm::dvec3 v;
        for (int i = 0; i < 3; ++i) v[i] = number(n, c->items[i], "c", where);
        // OpenSCAD writes [-1, -1, -1, a] for color(alpha = a): keep the inherited colour.
        if (!(v.x < 0.0 && v.y < 0.0 && v.z < 0.0)) {
          for (int i = 0; i < 3; ++i) {
            if (!(v[i] >= 0.0 && v[i] <= 1.0)) fail(c->items[i], fmt::format("color: component {} must lie in [0, 1]", i), where);
          }
          rgb = v;
        }
      }
      std::optional<DraftNode> g = group(children(n, where, depth), n, where);
      // The innermost colour wins, as in OpenSCAD: keep a colour already on the part.
      if (g && rgb && !g->node.color) g->node.color = rgb;
      return g;
    }

    if (name == "difference") {
      // Disabled (% or *) children are not part of the tree, so the first live child is the base.
      // Empty parts are dropped; without the base there is nothing to subtract from.
      std::vector<CsgNode*> live;
      for (CsgNode& c : n.children)
        if (!c.disabled) live.push_back(&c);
      if (live.empty()) return std::nullopt;
      std::optional<DraftNode> first = node(*live.front(), where, depth + 1);
      if (!first) return std::nullopt;
      std::vector<DraftNode> parts;
      parts.push_back(std::move(*first));
      for (std::size_t i = 1; i < live.size(); ++i) {
        if (auto d = node(*live[i], where, depth + 1)) parts.push_back(std::move(*d));
      }
      if (parts.size() == 1) return std::move(parts.front());
      DraftNode d = make(NodeKind::difference, n, where);
      d.children = std::move(parts);
      return d;
    }

    if (name == "intersection") {
      std::vector<DraftNode> parts;
      for (CsgNode& c : n.children) {
        auto d = node(c, where, depth + 1);
        if (!d) {
          if (c.disabled) continue;
          return std::nullopt;  // the intersection with nothing is nothing
        }
        parts.push_back(std::move(*d));
      }
      if (parts.empty()) return std::nullopt;
      if (parts.size() == 1) return std::move(parts.front());
      DraftNode d = make(NodeKind::intersection, n, where);
      d.children = std::move(parts);
      return d;
    }

    if (name == "multmatrix") {
      const CsgValue* m = find(n, "m", 0);
      if (!m) fail(n, "multmatrix: missing the matrix", where);
      if (m->type != CsgValue::Type::Vector || m->items.size() != 4) fail(*m, "multmatrix: expected a 4x4 matrix", where);
      glm::dmat3 a(1.0);
      glm::dvec3 t(0.0);
      for (int row = 0; row < 4; ++row) {
        const std::vector<double> r = vector(n, m->items[row], "m", 4, where);
        for (int col = 0; col < 4; ++col) {
          if (row < 3 && col < 3) a[col][row] = r[col];
          if (row < 3 && col == 3) t[row] = r[col];
          if (row == 3 && r[col] != (col == 3 ? 1.0 : 0.0)) {
            fail(m->items[row], "multmatrix: the last row must be [0, 0, 0, 1] (affine maps only)", where);
          }
        }
      }
      std::vector<DraftNode> parts = children(n, where, depth);
      if (parts.empty()) return std::nullopt;
      if (a == glm::dmat3(1.0) && t == glm::dvec3(0.0)) return group(std::move(parts), n, where);
      const PointTransform xf = detail::make_affine(a, t, loc(m->line, m->col), where);
      const NodeKind kind = xf.map == PointMap::Translate ? NodeKind::translate
                            : xf.map == PointMap::Diagonal ? NodeKind::scale
                                                           : NodeKind::matrix;
      return wrap(kind, xf, std::move(parts), n, where);
    }

    if (name == "cube") {
      no_children(n, where);
      glm::dvec3 size(1.0);
      if (const CsgValue* s = find(n, "size", 0)) {
        if (s->type == CsgValue::Type::Number) {
          size = glm::dvec3(number(n, *s, "size", where));
        } else {
          const std::vector<double> v = vector(n, *s, "size", 3, where);
          size = glm::dvec3(v[0], v[1], v[2]);
        }
      }
      for (int i = 0; i < 3; ++i) positive(n, size[i], "size", where);
      const bool center = boolean_or(n, "center", false, where);
      DraftNode box = make(NodeKind::box, n, where);
      box.node.half_size = 0.5 * size;
      if (center) return box;
      std::vector<DraftNode> parts;
      parts.push_back(std::move(box));
      return wrap(NodeKind::translate, detail::make_translate(0.5 * size), std::move(parts), n, where);
    }

    if (name == "sphere") {
      no_children(n, where);
      DraftNode s = make(NodeKind::sphere, n, where);
      s.node.r = sphere_radius(n, where);
      return s;
    }

    if (name == "cylinder") {
      no_children(n, where);
      const double h = number_or(n, "h", 1.0, where);
      double r = number_or(n, "r", std::nan(""), where);
      if (std::isnan(r)) r = 0.5 * number_or(n, "d", 2.0, where);
      double r1 = number_or(n, "r1", std::nan(""), where);
      if (std::isnan(r1)) r1 = find(n, "d1") ? 0.5 * number_or(n, "d1", 2.0, where) : r;
      double r2 = number_or(n, "r2", std::nan(""), where);
      if (std::isnan(r2)) r2 = find(n, "d2") ? 0.5 * number_or(n, "d2", 2.0, where) : r;
      positive(n, h, "h", where);
      if (!(r1 >= 0.0)) fail(n, fmt::format("cylinder: \"r1\" must be >= 0 (got {})", r1), where);
      if (!(r2 >= 0.0)) fail(n, fmt::format("cylinder: \"r2\" must be >= 0 (got {})", r2), where);
      if (r1 == 0.0 && r2 == 0.0) fail(n, "cylinder: \"r1\" and \"r2\" cannot both be 0", where);
      const bool center = boolean_or(n, "center", false, where);
      DraftNode c = make(r1 == r2 ? NodeKind::cylinder : NodeKind::cone, n, where);
      c.node.axis = Axis::Z;
      c.node.half_h = 0.5 * h;
      c.node.r = r1;
      c.node.r1 = r1;
      c.node.r2 = r2;
      if (center) return c;
      std::vector<DraftNode> parts;
      parts.push_back(std::move(c));
      return wrap(NodeKind::translate, detail::make_translate(glm::dvec3(0.0, 0.0, 0.5 * h)), std::move(parts), n,
                  where);
    }

    if (name == "minkowski") {
      // Only the rounding idiom minkowski() { X; sphere(r); }: the offset of X by r.
      std::vector<CsgNode*> live;
      for (CsgNode& c : n.children)
        if (!c.disabled) live.push_back(&c);
      const auto is_sphere = [](const CsgNode* c) { return c->name == "sphere" && c->children.empty(); };
      if (live.size() != 2 || !(is_sphere(live[0]) || is_sphere(live[1]))) {
        fail(n, "unsupported minkowski: only minkowski() { X; sphere(r); } (X rounded by r) is supported", where);
      }
      CsgNode* sphere = is_sphere(live[1]) ? live[1] : live[0];
      CsgNode* other = sphere == live[1] ? live[0] : live[1];
      const double r = sphere_radius(*sphere, where + "/sphere");
      std::optional<DraftNode> x = node(*other, where, depth + 1);
      if (!x) return std::nullopt;
      DraftNode off = make(NodeKind::offset, n, where);
      off.node.r = r;
      off.children.push_back(std::move(*x));
      return off;
    }

    fail(n, fmt::format("unsupported OpenSCAD node {} (qtrace reads {})", detail::quote(name), kSupported), where);
  }
};

}  // namespace

Scene parse_csg_scene(std::string_view text, const std::string& file_name) {
  if (text.size() > kMaxFileBytes) {
    throw_input_error(SourceLoc{file_name, 0, 0}, fmt::format("the text is larger than {} MiB (the limit)", kMaxFileBytes >> 20));
  }
  Parser parser(text, file_name);
  std::vector<CsgNode> top = parser.file();
  Converter converter(file_name);
  return converter.convert(top);
}

}  // namespace qtrace::scene
