#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "heatmap.hpp"

namespace qtrace::io {
namespace {

// A 3x5 pixel font for the legend labels, one row per 3-bit pattern: the digits, then the signs,
// the decimal point and the exponent letter that printf's %g needs.
constexpr std::uint8_t kDigits[10][5] = {
    {7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1},
    {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1}, {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7}};
constexpr std::uint8_t kMinus[5] = {0, 0, 7, 0, 0}, kPlus[5] = {0, 2, 7, 2, 0}, kPoint[5] = {0, 0, 0, 0, 2},
                       kExponent[5] = {7, 5, 7, 4, 7};

const std::uint8_t* glyph(char ch) {
  if (ch >= '0' && ch <= '9') return kDigits[ch - '0'];
  switch (ch) {
    case '-': return kMinus;
    case '+': return kPlus;
    case '.': return kPoint;
    case 'e': return kExponent;
    default: return nullptr;  // a blank
  }
}

void put(Heatmap& h, int x, int y, std::array<std::uint8_t, 3> c) {
  if (x < 0 || y < 0 || x >= h.width || y >= h.height) return;
  auto* p = &h.rgba[(std::size_t(y) * h.width + x) * 4];
  p[0] = c[0], p[1] = c[1], p[2] = c[2], p[3] = 255;
}

// Draws `text` (the characters of kDigits and glyph()) with its top-left corner at (x, y), each
// font pixel `s` x `s`.
void draw_number(Heatmap& h, const std::string& text, int x, int y, int s) {
  for (char ch : text) {
    if (const std::uint8_t* g = glyph(ch)) {
      for (int row = 0; row < 5; ++row)
        for (int col = 0; col < 3; ++col)
          if (g[row] & (4 >> col))
            for (int dy = 0; dy < s; ++dy)
              for (int dx = 0; dx < s; ++dx) put(h, x + col * s + dx, y + row * s + dy, {255, 255, 255});
    }
    x += 4 * s;
  }
}

int text_width(const std::string& text, int s) { return int(text.size()) * 4 * s; }

// The legend strip: rows [top, h.height) of `h`, font pixel size `s`. A colour bar from `colors(0)`
// to `colors(1)` between the two labels, with a dark tick across the bar at each t in `ticks`.
template <class Colors>
void draw_legend(Heatmap& h, int top, int s, const std::string& left, const std::string& right, Colors colors,
                 const std::vector<double>& ticks = {}) {
  const int legend = h.height - top;
  for (int y = top; y < h.height; ++y)
    for (int x = 0; x < h.width; ++x) put(h, x, y, {24, 24, 24});
  const int right_w = text_width(right, s);
  const int bar_x0 = 3 + text_width(left, s) + 3, bar_x1 = h.width - right_w - 6;
  for (int x = bar_x0; x < bar_x1; ++x) {
    auto c = colors(double(x - bar_x0) / std::max(1, bar_x1 - bar_x0 - 1));
    for (int y = top + 3; y < top + legend - 3; ++y) put(h, x, y, c);
  }
  for (double t : ticks) {
    const int x = bar_x0 + int(std::lround(t * (bar_x1 - bar_x0 - 1)));
    for (int y = top + 3; y < top + legend - 3; ++y) put(h, x, y, {0, 0, 0});
  }
  const int label_y = top + 3 + (legend - 6 - 5 * s) / 2;
  draw_number(h, left, 3, label_y, s);
  draw_number(h, right, h.width - right_w - 2, label_y, s);
}

// The colour at t in [0, 1] of a piecewise-linear scale through five equally spaced anchors.
std::array<std::uint8_t, 3> through_anchors(const double (&anchors)[5][3], double t) {
  const double x = std::clamp(t, 0.0, 1.0) * 4;
  const int i = std::min(int(x), 3);
  const double f = x - i;
  std::array<std::uint8_t, 3> c;
  for (int k = 0; k < 3; ++k)
    c[k] = std::uint8_t(std::lround(255 * (anchors[i][k] * (1 - f) + anchors[i + 1][k] * f)));
  return c;
}

}  // namespace

std::array<std::uint8_t, 3> heat_color(double t) {
  // Piecewise-linear through five anchors.
  static constexpr double anchors[5][3] = {
      {0.05, 0.05, 0.35}, {0.0, 0.45, 0.85}, {0.1, 0.85, 0.75}, {0.95, 0.85, 0.1}, {0.85, 0.1, 0.05}};
  return through_anchors(anchors, t);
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
  // The colour bar spans the middle of the strip; labels 0 (left) and the maximum (right).
  draw_legend(h, height, scale, "0", std::to_string(int(std::lround(max_value))), heat_color);
  return h;
}

std::array<std::uint8_t, 3> diverging_color(double t) {
  // Blue through a light grey to red, piecewise-linear through five anchors; symmetric in lightness,
  // so that equal distances from the centre look equally strong on either side.
  static constexpr double anchors[5][3] = {
      {0.10, 0.20, 0.60}, {0.40, 0.60, 0.90}, {0.92, 0.92, 0.92}, {0.90, 0.55, 0.40}, {0.65, 0.08, 0.10}};
  return through_anchors(anchors, t);
}

std::string legend_label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v == 0 ? 0.0 : v);  // no "-0"
  return buf;
}

Heatmap make_value_map(const std::vector<float>& values, int width, int height, int scale, ColorScale colors,
                       double lo, double hi) {
  scale = std::max(1, scale);
  if (!(hi > lo)) hi = lo + 1;  // a constant field still gets a bar
  auto color = [&](double t) { return colors == ColorScale::diverging ? diverging_color(t) : heat_color(t); };
  Heatmap h;
  // At least 256 pixels wide, so that the legend's labels fit beside a bar even for a narrow slice.
  h.width = std::max(width * scale, 256);
  const int font = std::max(2, h.width / 128);
  const int legend = 9 * font + 6;
  h.height = height * scale + legend;
  h.rgba.assign(std::size_t(h.width) * h.height * 4, 0);
  for (int y = 0; y < height * scale; ++y)
    for (int x = 0; x < h.width; ++x) put(h, x, y, {24, 24, 24});
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const float v = values[std::size_t(y) * width + x];
      const auto c = std::isnan(v) ? std::array<std::uint8_t, 3>{110, 110, 110} : color((v - lo) / (hi - lo));
      for (int dy = 0; dy < scale; ++dy)
        for (int dx = 0; dx < scale; ++dx) put(h, x * scale + dx, y * scale + dy, c);
    }
  std::vector<double> ticks;
  if (lo < 0 && hi > 0) ticks.push_back(-lo / (hi - lo));  // where 0 lies
  draw_legend(h, height * scale, font, legend_label(lo), legend_label(hi), color, ticks);
  return h;
}

}  // namespace qtrace::io
