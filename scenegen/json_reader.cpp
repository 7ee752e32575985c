#include "json_reader.hpp"

#include <unordered_set>

#include <fmt/format.h>

#include "scene.hpp"
#include "scene_build.hpp"

namespace qtrace::scene::json {

std::string_view type_name(Type type) {
  switch (type) {
    case Type::Null: return "null";
    case Type::Bool: return "a boolean";
    case Type::Number: return "a number";
    case Type::String: return "a string";
    case Type::Array: return "an array";
    case Type::Object: return "an object";
  }
  return "?";
}

const Value* Value::find(std::string_view key) const {
  for (const Member& m : members)
    if (m.key == key) return &m.value;
  return nullptr;
}

std::string escape_path_segment(std::string_view key) {
  std::string out;
  for (char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

namespace {

class Parser {
 public:
  Parser(std::string_view text, const std::string& file) : s_(text), file_(file) {}

  Value document() {
    if (s_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;  // UTF-8 byte order mark
    skip_ws();
    if (at_end()) fail("the file is empty: expected a JSON object");
    Value v = value(1);
    skip_ws();
    if (!at_end()) fail(fmt::format("unexpected {} after the end of the JSON document", describe_here()));
    return v;
  }

 private:
  std::string_view s_;
  const std::string& file_;
  std::size_t pos_ = 0;
  int line_ = 1, col_ = 1;
  std::vector<std::string> path_;
  int values_ = 0;  // values read so far (kMaxValues)

  bool at_end() const { return pos_ >= s_.size(); }
  char peek() const { return s_[pos_]; }

  void advance() { detail::advance_position(s_[pos_++], line_, col_); }

  std::string path() const {
    std::string p;
    for (const std::string& seg : path_) p += "/" + seg;
    return p;
  }

  [[noreturn]] void fail_at(int line, int col, std::string_view message) const {
    throw_input_error(SourceLoc{file_, line, col}, message, detail::shorten_path(path()));
  }
  [[noreturn]] void fail(std::string_view message) const { fail_at(line_, col_, message); }

  std::string describe_here() const { return detail::describe_character(s_.substr(pos_)); }

  void skip_ws() {
    while (!at_end()) {
      const char c = peek();
      if (c != ' ' && c != '\t' && c != '\n' && c != '\r') break;
      advance();
    }
  }

  void expect(char c, std::string_view what) {
    if (at_end() || peek() != c) fail(fmt::format("expected {}, found {}", what, describe_here()));
    advance();
  }

  Value value(int depth) {
    skip_ws();
    if (at_end()) fail("unexpected end of file: expected a value");
    // Counted before the value is built: a huge flat file stops here, with little memory spent.
    if (++values_ > kMaxValues) {
      fail(fmt::format("more than {} JSON values in the file (the limit: {} per node at the {}-node limit)", kMaxValues,
                       kMaxValues / kMaxNodes, kMaxNodes));
    }
    Value v;
    v.line = line_;
    v.col = col_;
    const char c = peek();
    if (c == '{' || c == '[') {
      // Checked before recursing: the stack never grows past kMaxJsonNesting frames.
      if (depth > kMaxJsonNesting) {
        fail(fmt::format("arrays and objects nested deeper than {} levels (the limit; a scene tree may be at most "
                         "{} nodes deep)",
                         kMaxJsonNesting, kMaxDepth));
      }
      if (c == '{') {
        object(v, depth);
      } else {
        array(v, depth);
      }
    } else if (c == '"') {
      v.type = Type::String;
      v.text = string();
    } else if (c == 't' || c == 'f' || c == 'n') {
      literal(v);
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      v.type = Type::Number;
      v.number = number();
    } else if (c == 'N' || c == 'I' || c == '+' || c == '.') {
      fail(fmt::format("{} does not start a JSON number: NaN, Infinity, '+' and a leading '.' are not JSON, and every "
                       "number must be finite",
                       describe_here()));
    } else {
      fail(fmt::format("unexpected {}: expected a value", describe_here()));
    }
    return v;
  }

  void object(Value& v, int depth) {
    v.type = Type::Object;
    advance();  // '{'
    skip_ws();
    if (!at_end() && peek() == '}') {
      advance();
      return;
    }
    std::unordered_set<std::string> keys;
    for (;;) {
      skip_ws();
      if (at_end() || peek() != '"') {
        fail(fmt::format("expected a key in double quotes, found {}", describe_here()));
      }
      Member m;
      m.line = line_;
      m.col = col_;
      m.key = string();
      if (!keys.insert(m.key).second) fail_at(m.line, m.col, fmt::format("duplicate key {}", detail::quote(m.key)));
      skip_ws();
      expect(':', "':' after the key");
      path_.push_back(escape_path_segment(m.key));
      m.value = value(depth + 1);
      path_.pop_back();
      v.members.push_back(std::move(m));
      skip_ws();
      if (at_end()) fail("unexpected end of file: expected ',' or '}' to continue the object");
      if (peek() == ',') {
        advance();
        skip_ws();
        if (!at_end() && peek() == '}') fail("trailing comma before '}'");
        continue;
      }
      if (peek() == '}') {
        advance();
        return;
      }
      fail(fmt::format("expected ',' or '}}' after an object member, found {}", describe_here()));
    }
  }

  void array(Value& v, int depth) {
    v.type = Type::Array;
    advance();  // '['
    skip_ws();
    if (!at_end() && peek() == ']') {
      advance();
      return;
    }
    for (;;) {
      if (v.items.size() >= static_cast<std::size_t>(kMaxArrayElements)) {
        skip_ws();
        fail(fmt::format("an array of more than {} elements (the limit; a \"children\" array is the longest a scene "
                         "needs)",
                         kMaxArrayElements));
      }
      path_.push_back(std::to_string(v.items.size()));
      v.items.push_back(value(depth + 1));
      path_.pop_back();
      skip_ws();
      if (at_end()) fail("unexpected end of file: expected ',' or ']' to continue the array");
      if (peek() == ',') {
        advance();
        skip_ws();
        if (!at_end() && peek() == ']') fail("trailing comma before ']'");
        continue;
      }
      if (peek() == ']') {
        advance();
        return;
      }
      fail(fmt::format("expected ',' or ']' after an array element, found {}", describe_here()));
    }
  }

  void literal(Value& v) {
    const int line = line_, col = col_;
    std::size_t end = pos_;
    while (end < s_.size() && std::isalpha(static_cast<unsigned char>(s_[end]))) ++end;
    const std::string_view word = s_.substr(pos_, end - pos_);
    if (word == "true" || word == "false") {
      v.type = Type::Bool;
      v.boolean = word == "true";
    } else if (word == "null") {
      v.type = Type::Null;
    } else {
      fail_at(line, col, fmt::format("invalid literal {} (expected true, false, null, a number, a string, an array "
                                     "or an object)",
                                     detail::quote(word)));
    }
    while (pos_ < end) advance();
  }

  unsigned hex4() {
    unsigned value = 0;
    for (int i = 0; i < 4; ++i) {
      if (at_end()) fail("unexpected end of file in a \\u escape");
      const char c = peek();
      unsigned d = 0;
      if (c >= '0' && c <= '9') {
        d = static_cast<unsigned>(c - '0');
      } else if (c >= 'a' && c <= 'f') {
        d = static_cast<unsigned>(c - 'a' + 10);
      } else if (c >= 'A' && c <= 'F') {
        d = static_cast<unsigned>(c - 'A' + 10);
      } else {
        fail(fmt::format("expected 4 hexadecimal digits after \\u, found {}", describe_here()));
      }
      value = value * 16 + d;
      advance();
    }
    return value;
  }

  static void append_utf8(std::string& out, unsigned cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  std::string string() {
    const int line = line_, col = col_;
    advance();  // '"'
    std::string out;
    for (;;) {
      if (at_end()) fail_at(line, col, "unterminated string (no closing '\"')");
      const char c = peek();
      if (c == '"') {
        advance();
        return out;
      }
      if (static_cast<unsigned char>(c) < 0x20) {
        fail(c == '\n' ? std::string("unterminated string (a line break inside a string must be written \\n)")
                       : fmt::format("invalid {} in a string (control characters must be written as escapes, "
                                     "e.g. \\u{:04x})",
                                     describe_here(), static_cast<unsigned>(c)));
      }
      if (c != '\\') {
        out += c;
        advance();
        continue;
      }
      advance();  // '\\'
      if (at_end()) fail_at(line, col, "unterminated string (no closing '\"')");
      const char e = peek();
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          advance();
          unsigned cp = hex4();
          if (cp >= 0xDC00 && cp <= 0xDFFF) fail("invalid \\u escape: a low surrogate without a high surrogate");
          if (cp >= 0xD800 && cp <= 0xDBFF) {
            if (s_.substr(pos_, 2) != "\\u") fail("invalid \\u escape: a high surrogate must be followed by \\uDC00-\\uDFFF");
            advance();
            advance();
            const unsigned low = hex4();
            if (low < 0xDC00 || low > 0xDFFF) fail("invalid \\u escape: a high surrogate must be followed by \\uDC00-\\uDFFF");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
          }
          append_utf8(out, cp);
          continue;
        }
        default: {
          const unsigned char u = static_cast<unsigned char>(e);
          fail(u >= 0x20 && u < 0x7f
                   ? fmt::format("invalid escape \"\\{}\" in a string (the escapes are \\\" \\\\ \\/ \\b \\f \\n \\r \\t "
                                 "and \\uXXXX)",
                                 static_cast<char>(e))
                   : fmt::format("invalid escape in a string: a backslash followed by {}", describe_here()));
        }
      }
      advance();
    }
  }

  double number() {
    const int line = line_, col = col_;
    const std::size_t start = pos_;
    auto digits = [&] {
      std::size_t n = 0;
      while (!at_end() && peek() >= '0' && peek() <= '9') {
        advance();
        ++n;
      }
      return n;
    };
    if (peek() == '-') {
      advance();
      if (!at_end() && peek() == 'I') fail_at(line, col, "-Infinity is not JSON: every number must be finite");
    }
    if (at_end() || !(peek() >= '0' && peek() <= '9')) fail(fmt::format("expected a digit, found {}", describe_here()));
    if (peek() == '0') {
      advance();
      if (!at_end() && peek() >= '0' && peek() <= '9') fail_at(line, col, "numbers may not have leading zeros");
    } else {
      digits();
    }
    if (!at_end() && peek() == '.') {
      advance();
      if (digits() == 0) fail(fmt::format("expected a digit after '.', found {}", describe_here()));
    }
    if (!at_end() && (peek() == 'e' || peek() == 'E')) {
      advance();
      if (!at_end() && (peek() == '+' || peek() == '-')) advance();
      if (digits() == 0) fail(fmt::format("expected a digit in the exponent, found {}", describe_here()));
    }
    // The grammar is checked; parse_decimal reads the value or rejects one a double cannot hold.
    const std::string_view literal = s_.substr(start, pos_ - start);
    return detail::parse_decimal(literal, SourceLoc{file_, line, col}, detail::shorten_path(path()));
  }
};

}  // namespace

Value parse(std::string_view text, const std::string& file_name) {
  if (text.size() > kMaxFileBytes) {
    throw_input_error(SourceLoc{file_name, 0, 0}, fmt::format("the text is larger than {} MiB (the limit)", kMaxFileBytes >> 20));
  }
  Parser parser(text, file_name);
  return parser.document();
}

}  // namespace qtrace::scene::json
