#pragma once
// Per-pixel work as a picture: a colour-mapped image of iterations (or evaluations) per pixel, with a
// legend strip below it (colour bar from 0 to the maximum, both ends labelled).
#include <array>
#include <cstdint>
#include <vector>

namespace qtrace::io {

// An perceptually ordered colour map (dark blue -> cyan -> yellow -> red) at t in [0, 1], RGB 0..255.
std::array<std::uint8_t, 3> heat_color(double t);

struct Heatmap {
  int width = 0, height = 0;          // height includes the legend strip
  std::vector<std::uint8_t> rgba;
};

// values: one per pixel (width x height), row 0 at the top. The scale runs from 0 to max(values)
// (at least 1). Pixels with value 0 are drawn black (no work: the ray missed the bounding box).
Heatmap make_heatmap(const std::vector<float>& values, int width, int height);

}  // namespace qtrace::io
