#pragma once
// The per-pixel outputs of a render, as read back from the GPU, and typed access to them.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace qtrace::render {

// Per-pixel termination status (AOV channel 3); the values of QT_STATUS_* in glsl/render_interface.h.
inline constexpr std::uint32_t kStatusMiss = 0, kStatusHit = 1, kStatusUnconverged = 2;

// One pixel of the AOV image.
struct AovPixel {
  float depth;        // ray parameter t where the ray stopped; +inf on a miss
  float iterations;   // steps taken
  float evaluations;  // scene SDF calls
  std::uint32_t status;
};

struct RenderImages {
  std::uint32_t width = 0, height = 0;
  std::vector<std::uint8_t> color;   // RGBA8, row 0 at the top
  std::vector<float> aov;            // 4 per pixel: depth (+inf on miss), iterations, SDF evaluations, status
  std::vector<float> normal;         // 4 per pixel: xyz unit normal (0 on miss), 0
  std::vector<float> leaves;         // with the tape interpreter: leaves evaluated along each ray; else empty

  std::size_t pixels() const { return std::size_t(width) * height; }
  AovPixel aov_at(std::size_t i) const {
    const float* p = &aov[i * 4];
    return {p[0], p[1], p[2], static_cast<std::uint32_t>(p[3])};
  }
  glm::vec3 normal_at(std::size_t i) const { return {normal[i * 4], normal[i * 4 + 1], normal[i * 4 + 2]}; }
};

}  // namespace qtrace::render
