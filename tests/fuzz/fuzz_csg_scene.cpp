// libFuzzer target: the OpenSCAD .csg reader through to GLSL emission (tools/fuzz.sh runs it).
// A broken property aborts, which libFuzzer reports as a crash and saves the input.
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "scene_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const qtrace::fuzz::Outcome out =
      qtrace::fuzz::check_scene_text(qtrace::fuzz::Format::Csg, {reinterpret_cast<const char*>(data), size});
  if (!out.problem.empty()) {
    std::fprintf(stderr, "qtrace fuzz: %s\n", out.problem.c_str());
    std::abort();
  }
  return 0;
}
