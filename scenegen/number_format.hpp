#pragma once
// Number formatting for generated GLSL: the shortest decimal that reads back as the same double
// (round-trip exact, locale-independent), always with a '.' or an exponent so that it is a
// floating-point constant in GLSL ("1.0", "0.1", "1e-09", "2.5e+20").
#include <string>

namespace qtrace::scene {

std::string format_double(double x);

}  // namespace qtrace::scene
