#include "camera.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace qtrace::render {

CameraBasis camera_basis(const scene::Camera& c) {
  const glm::dvec3 to_target = c.target - c.eye;
  const double fl = glm::length(to_target);
  if (!(fl > 0)) throw std::invalid_argument("camera: eye and target coincide");
  const glm::dvec3 f = to_target / fl;
  const glm::dvec3 r = glm::cross(f, c.up);
  const double rl = glm::length(r);
  if (!(rl > 1e-9 * glm::length(c.up))) throw std::invalid_argument("camera: up is parallel to the view direction (or zero)");
  if (!(c.fov_y_deg > 0 && c.fov_y_deg < 180)) throw std::invalid_argument("camera: fov must be in (0, 180) degrees");
  const glm::dvec3 right = r / rl;
  return {c.eye, f, right, glm::cross(right, f), std::tan(c.fov_y_deg * std::numbers::pi / 360.0)};
}

glm::dvec3 pixel_ray(const CameraBasis& b, int x, int y, int width, int height) {
  const double sx = (2.0 * (x + 0.5) / width - 1.0) * b.tan_half_fov * double(width) / height;
  const double sy = (1.0 - 2.0 * (y + 0.5) / height) * b.tan_half_fov;
  return glm::normalize(b.forward + sx * b.right + sy * b.up);
}

PixelRect box_pixels(const CameraBasis& b, const glm::dvec3& lo, const glm::dvec3& hi, int width, int height,
                     double margin) {
  const PixelRect whole{0, 0, width, height};
  const double aspect = double(width) / height;
  double x_min = INFINITY, x_max = -INFINITY, y_min = INFINITY, y_max = -INFINITY;
  const double near = 1e-6 * glm::length(hi - lo);
  for (int corner = 0; corner < 8; ++corner) {
    const glm::dvec3 v = glm::dvec3(corner & 1 ? hi.x : lo.x, corner & 2 ? hi.y : lo.y, corner & 4 ? hi.z : lo.z) - b.eye;
    const double z = glm::dot(v, b.forward);
    if (!(z > near)) return whole;
    // pixel_ray inverted: sx = (2 (x + 0.5) / width - 1) tan aspect, sy = (1 - 2 (y + 0.5) / height) tan.
    const double sx = glm::dot(v, b.right) / z, sy = glm::dot(v, b.up) / z;
    const double x = (sx / (b.tan_half_fov * aspect) + 1.0) * 0.5 * width - 0.5;
    const double y = (1.0 - sy / b.tan_half_fov) * 0.5 * height - 0.5;
    x_min = std::min(x_min, x), x_max = std::max(x_max, x), y_min = std::min(y_min, y), y_max = std::max(y_max, y);
  }
  auto clip = [](double v, int n) { return int(std::clamp(v, 0.0, double(n))); };
  return {clip(std::floor(x_min - margin), width), clip(std::floor(y_min - margin), height),
          clip(std::floor(x_max + margin) + 1.0, width), clip(std::floor(y_max + margin) + 1.0, height)};
}

}  // namespace qtrace::render
