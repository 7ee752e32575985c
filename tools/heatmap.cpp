#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "heatmap.hpp"

namespace qtrace::io {
namespace {

// A 3x5 pixel font for the digits of the legend labels, one row per 3-bit pattern.
constexpr std::uint8_t kDigits[10][5] = {
    {7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1},
    {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1}, {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7}};

void put(Heatmap& h, int x, int y, std::array<std::uint8_t, 3> c) {
  if (x < 0 || y < 0 || x >= h.width || y >= h.height) return;
  auto* p = &h.rgba[(std::size_t(y) * h.width + x) * 4];
  p[0] = c[0], p[1] = c[1], p[2] = c[2], p[3] = 255;
}

// Draws `text` (digits only) with its top-left corner at (x, y), each font pixel `s` x `s`.
void draw_number(Heatmap& h, const std::string& text, int x, int y, int s) {
  for (char ch : text) {
    if (ch >= '0' && ch <= '9') {
      for (int row = 0; row < 5; ++row)
        for (int col = 0; col < 3; ++col)
          if (kDigits[ch - '0'][row] & (4 >> col))
            for (int dy = 0; dy < s; ++dy)
              for (int dx = 0; dx < s; ++dx) put(h, x + col * s + dx, y + row * s + dy, {255, 255, 255});
    }
    x += 4 * s;
  }
}

}  // namespace

std::array<std::uint8_t, 3> heat_color(double t) {
  t = std::clamp(t, 0.0, 1.0);
  // Piecewise-linear through five anchors.
  static constexpr double anchors[5][3] = {
      {0.05, 0.05, 0.35}, {0.0, 0.45, 0.85}, {0.1, 0.85, 0.75}, {0.95, 0.85, 0.1}, {0.85, 0.1, 0.05}};
  const double x = t * 4;
  const int i = std::min(int(x), 3);
  const double f = x - i;
  std::array<std::uint8_t, 3> c;
  for (int k = 0; k < 3; ++k)
    c[k] = std::uint8_t(std::lround(255 * (anchors[i][k] * (1 - f) + anchors[i + 1][k] * f)));
  return c;
}

Heatmap make_heatmap(const std::vector<float>& values, int width, int height) {
  const float max_value = std::max(1.0f, *std::max_element(values.begin(), values.end()));
  const int scale = std::max(1, width / 200);      // font pixel size
  const int legend = 9 * scale + 6;                 // bar + labels
  Heatmap h;
  h.width = width;
  h.height = height + legend;
  h.rgba.assign(std::size_t(h.width) * h.height * 4, 0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      float v = values[std::size_t(y) * width + x];
      put(h, x, y, v <= 0 ? std::array<std::uint8_t, 3>{0, 0, 0} : heat_color(v / max_value));
    }
  for (int y = height; y < h.height; ++y)
    for (int x = 0; x < width; ++x) put(h, x, y, {24, 24, 24});
  // The colour bar spans the middle of the strip; labels 0 (left) and the maximum (right).
  const std::string max_label = std::to_string(int(std::lround(max_value)));
  const int label_w = int(max_label.size()) * 4 * scale;
  const int bar_x0 = 3 + 4 * scale + 3, bar_x1 = width - label_w - 6;
  for (int x = bar_x0; x < bar_x1; ++x) {
    auto c = heat_color(double(x - bar_x0) / std::max(1, bar_x1 - bar_x0 - 1));
    for (int y = height + 3; y < height + legend - 3; ++y) put(h, x, y, c);
  }
  draw_number(h, "0", 3, height + 3 + (legend - 6 - 5 * scale) / 2, scale);
  draw_number(h, max_label, width - label_w - 2, height + 3 + (legend - 6 - 5 * scale) / 2, scale);
  return h;
}

}  // namespace qtrace::io
