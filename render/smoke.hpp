#pragma once
// The compute path end to end without a scene (qtrace smoke): glsl/test_pattern.comp writes a known
// function of the pixel position into an rgba32f storage image, timed with timestamp queries.
#include <cstdint>
#include <vector>

#include "engine/context.hpp"

namespace qtrace::render {

struct TestPattern {
  std::uint32_t width = 0, height = 0;
  std::vector<float> rgba;   // 4 floats per pixel, row 0 at the top
  double first_ms = 0;       // GPU time of the first dispatch (on lavapipe: includes the JIT)
  double ms = 0;             // GPU time of the second dispatch
};

TestPattern render_test_pattern(const engine::Context& ctx, std::uint32_t width, std::uint32_t height);

}  // namespace qtrace::render
