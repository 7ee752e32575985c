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

}  // namespace qtrace::render
