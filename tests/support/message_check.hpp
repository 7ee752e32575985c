#pragma once
// Checks that an error message is safe to print and has the documented shape. Written
// independently of scenegen's printable(), so that the escape tests do not grade the function
// under test with itself. Header-only and free of GoogleTest: the libFuzzer targets use it too.
#include <cstddef>
#include <string>
#include <string_view>

namespace qtrace::test {

// "" when `text` is valid UTF-8 without C0 controls (line breaks included), DEL, C1 controls
// (U+0080..U+009F) or bidirectional and line-separator controls; else what is wrong, and where.
inline std::string unsafe_for_terminal(std::string_view text) {
  const auto at = [&](std::size_t i, const char* what) { return std::string(what) + " at byte " + std::to_string(i); };
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c < 0x20) return at(i, "a C0 control character");
    if (c == 0x7f) return at(i, "DEL");
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t n = 0;
    unsigned cp = 0;
    if (c >= 0xC2 && c <= 0xDF) {
      n = 2, cp = c & 0x1Fu;
    } else if (c >= 0xE0 && c <= 0xEF) {
      n = 3, cp = c & 0x0Fu;
    } else if (c >= 0xF0 && c <= 0xF4) {
      n = 4, cp = c & 0x07u;
    } else {
      return at(i, "a byte that does not start UTF-8");
    }
    if (i + n > text.size()) return at(i, "a truncated UTF-8 sequence");
    for (std::size_t k = 1; k < n; ++k) {
      const unsigned char b = static_cast<unsigned char>(text[i + k]);
      if ((b & 0xC0) != 0x80) return at(i, "a broken UTF-8 sequence");
      cp = (cp << 6) | (b & 0x3Fu);
    }
    const unsigned min = n == 2 ? 0x80 : n == 3 ? 0x800 : 0x10000;
    if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return at(i, "an invalid UTF-8 sequence");
    if (cp <= 0x9F) return at(i, "a C1 control character");
    if (cp == 0x061C || cp == 0x200E || cp == 0x200F || (cp >= 0x2028 && cp <= 0x202E) || (cp >= 0x2066 && cp <= 0x2069)) {
      return at(i, "a bidirectional or line-separator control");
    }
    i += n;
  }
  return {};
}

// "" when `message` is one terminal-safe line starting "<file>:<line>:<col>: " with line, col >= 1;
// else what is wrong.
inline std::string bad_error_message(std::string_view message, std::string_view file) {
  if (std::string unsafe = unsafe_for_terminal(message); !unsafe.empty()) return "not terminal-safe: " + unsafe;
  if (message.substr(0, file.size()) != file || message.substr(file.size(), 1) != ":") return "does not start with the file name";
  std::size_t i = file.size() + 1;
  for (int part = 0; part < 2; ++part) {
    const std::size_t start = i;
    while (i < message.size() && message[i] >= '0' && message[i] <= '9') ++i;
    if (i == start || message[start] == '0') return "no line:col after the file name";
    if (i >= message.size() || message[i] != ':') return "no line:col after the file name";
    ++i;
  }
  if (message.substr(i, 1) != " " || message.size() <= i + 1) return "no message after file:line:col";
  return {};
}

}  // namespace qtrace::test
