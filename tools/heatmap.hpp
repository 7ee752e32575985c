#pragma once
// Numbers as pictures: a colour-mapped image of iterations (or evaluations) per pixel, or of any
// grid of values (the quadric field's slices), with a legend strip below it (a colour bar, both ends
// labelled).
#include <array>
#include <cstdint>
#include <string>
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

// A diverging colour map (blue -> light grey at t = 0.5 -> red), for signed values centred on 0.
std::array<std::uint8_t, 3> diverging_color(double t);

enum class ColorScale { sequential, diverging };  // heat_color, diverging_color
// The legend's number format: printf's %.3g, and 0 never "-0".
std::string legend_label(double v);

// values: width x height, row 0 at the top, each drawn as a scale x scale block (nearest neighbour),
// coloured from lo (t = 0) to hi (t = 1); NaN means "no value" and is drawn mid grey. The picture
// is at least 256 pixels wide (a narrow grid is padded on the right with the legend's background).
// The legend is labelled lo and hi, with a dark tick where 0 lies when lo < 0 < hi.
Heatmap make_value_map(const std::vector<float>& values, int width, int height, int scale, ColorScale colors,
                       double lo, double hi);

}  // namespace qtrace::io
