#pragma once
// A small strict JSON reader (RFC 8259) that records the line and column of every value and key,
// so that scene errors can say "file:line:col". Recursive descent with the nesting depth checked
// before each recursion (kMaxJsonNesting), so a 100 000-deep file is an error, not a stack overflow.
// Numbers must be finite: 1e999 is an error (it would be infinite), as are NaN and Infinity.
#include <string>
#include <string_view>
#include <vector>

namespace qtrace::scene::json {

enum class Type { Null, Bool, Number, String, Array, Object };
std::string_view type_name(Type type);  // "null", "a boolean", "a number", "a string", "an array", "an object"

struct Member;

struct Value {
  Type type = Type::Null;
  int line = 0, col = 0;
  bool boolean = false;
  double number = 0.0;
  std::string text;             // String
  std::vector<Value> items;     // Array
  std::vector<Member> members;  // Object, in file order (duplicate keys are an error)

  const Value* find(std::string_view key) const;
};

struct Member {
  std::string key;
  int line = 0, col = 0;  // of the key
  Value value;
};

// Throws InputError ("file:line:col: message (at /json/path)").
Value parse(std::string_view text, const std::string& file_name);

// "/root/children/3" style path segment escaping (RFC 6901: "~" -> "~0", "/" -> "~1").
std::string escape_path_segment(std::string_view key);

}  // namespace qtrace::scene::json
