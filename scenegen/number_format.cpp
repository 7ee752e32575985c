#include "number_format.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace qtrace::scene {

std::string format_double(double x) {
  if (!std::isfinite(x)) throw std::invalid_argument("format_double: not a finite number");
  if (x == 0.0) x = 0.0;  // -0 prints as 0
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, x);
  if (ec != std::errc()) throw std::runtime_error("format_double: to_chars failed");
  std::string out(buffer, end);
  if (out.find_first_of(".e") == std::string::npos) out += ".0";
  return out;
}

}  // namespace qtrace::scene
