#pragma once
// The property every fuzz input is checked for, shared by the libFuzzer targets and the
// deterministic replay test: a scene text goes through its reader and, if accepted, through the
// GLSL emitter; nothing crashes, every failure is a scene::InputError (so the qtrace command exits
// with code 2, never 1), and every message is one terminal-safe line starting "file:line:col: ".
#include <string>
#include <string_view>

namespace qtrace::fuzz {

enum class Format { Json, Csg };

struct Outcome {
  bool accepted = false;  // parsed and emitted
  std::string problem;    // "" when the property holds; else what broke it
};

Outcome check_scene_text(Format format, std::string_view text);

}  // namespace qtrace::fuzz
