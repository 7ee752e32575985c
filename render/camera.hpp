#pragma once
// The pinhole camera of every render: the scene format's camera (scene::Camera: eye, target, up,
// vertical field of view) and the orthonormal basis the render pass builds its rays from.
#include <glm/glm.hpp>

#include "scenegen/scene.hpp"

namespace qtrace::render {

// f = normalize(target - eye), r = normalize(cross(f, up)), u = cross(r, f). The ray of pixel (x, y)
// of a W x H image (y = 0 at the top) is normalize(f + sx r + sy u) with
//   sx = (2 (x + 0.5) / W - 1) tan(fov_y / 2) W / H,   sy = (1 - 2 (y + 0.5) / H) tan(fov_y / 2).
struct CameraBasis {
  glm::dvec3 eye, forward, right, up;
  double tan_half_fov;
};

// Throws std::invalid_argument when eye == target, up is parallel to the view direction (or zero),
// or the field of view is outside (0, 180) degrees.
CameraBasis camera_basis(const scene::Camera& camera);

// The unit ray direction of pixel (x, y), in double precision (the formula above).
glm::dvec3 pixel_ray(const CameraBasis& basis, int x, int y, int width, int height);

// Pixels x0 <= x < x1, y0 <= y < y1 of a width x height image.
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x0 >= x1 || y0 >= y1; }
};

// The pixels whose rays can meet the box [lo, hi]: the bounding rectangle of its corners' images,
// widened by `margin` pixels and clipped to the image (empty when the box is off screen). The rays
// that meet a box are those through its projection, the convex hull of its corners' images, when
// every corner lies in front of the eye; otherwise the whole image.
PixelRect box_pixels(const CameraBasis& basis, const glm::dvec3& lo, const glm::dvec3& hi, int width, int height,
                     double margin);

}  // namespace qtrace::render
