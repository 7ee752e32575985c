#include "camera.hpp"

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

}  // namespace qtrace::render
