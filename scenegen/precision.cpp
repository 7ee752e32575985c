// Whether float32 can hold the scene where it is (docs/scene-format.md, "Numbers and limits"). The
// GPU traces and evaluates in float32, whose numbers near a coordinate M are about M * 1.2e-7 apart:
// a primitive that spans only a few of those steps at its position has no shape left, and one that
// spans a few hundred renders with noise and stalled rays. Each bounded primitive's smallest
// dimension in the scene's frame is compared with the float32 spacing at the largest coordinate of
// its box (an error below kMinFeatureSteps: the geometry cannot be represented) and at the largest
// coordinate of its box or of the camera's eye (a warning below kWarnFeatureSteps: rays from the eye
// carry the eye's rounding too, so the view is degraded but the scene itself is not wrong).
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "scene_build.hpp"

namespace qtrace::scene {

double float32_spacing(double magnitude) {
  // Floats in [2^(e-1), 2^e) are 2^(e-24) apart; below the normal range the spacing is fixed.
  if (!(magnitude >= double(std::numeric_limits<float>::min()))) return std::ldexp(1.0, -149);
  int e = 0;
  std::frexp(magnitude, &e);
  return std::ldexp(1.0, e - 24);
}

namespace detail {
namespace {

// The map from the frame in which a node's children live to the scene's frame.
struct Frame {
  glm::dmat3 linear{1.0};
  glm::dvec3 offset{0.0};
  double smallest_scale = 1.0;  // its smallest singular value
};

// A primitive's smallest full dimension in its own frame: the detail that must stay resolvable.
// Planes have none (they are unbounded and flat).
double feature_size(const Node& n) {
  switch (n.kind) {
    case NodeKind::sphere: return 2.0 * n.r;
    case NodeKind::box: return 2.0 * std::min({n.half_size.x, n.half_size.y, n.half_size.z});
    case NodeKind::cylinder: return 2.0 * std::min(n.r, n.half_h);
    case NodeKind::cone: return 2.0 * std::min(std::max(n.r1, n.r2), n.half_h);
    case NodeKind::torus: return 2.0 * n.r;
    default: return std::numeric_limits<double>::infinity();
  }
}

double largest_coordinate(const glm::dvec3& v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); }
double largest_coordinate(const Aabb& b) { return std::max(largest_coordinate(b.lo), largest_coordinate(b.hi)); }

struct Worst {
  int node = -1;
  double steps = std::numeric_limits<double>::infinity();  // feature size / float32 spacing
  double size = 0.0, magnitude = 0.0;
  bool eye = false;  // the camera's eye, not the primitive's box, sets the magnitude
};

std::string describe(const Node& n, const Worst& w) {
  return fmt::format("this {} is {:.3g} across (its smallest dimension in the scene's frame) at coordinates up "
                     "to {:.3g}{}, where float32 numbers are {:.3g} apart: it spans {:.3g} float32 steps",
                     keyword(n.kind), w.size, w.magnitude, w.eye ? " (the camera's eye)" : "",
                     float32_spacing(w.magnitude), w.steps);
}

}  // namespace

namespace {

// The primitive with the fewest float32 steps, by its own position (geometry) and as seen from
// `eye` (view).
struct Survey {
  Worst geometry, view;
};

Survey survey(const Scene& scene, const glm::dvec3& eye) {
  const double eye_magnitude = largest_coordinate(eye);
  std::vector<Frame> frames(scene.nodes.size());
  Survey s;
  for (std::size_t i = 0; i < scene.nodes.size(); ++i) {  // pre-order: a parent's frame is ready
    const Node& n = scene.nodes[i];
    const Frame base = n.parent < 0 ? Frame{} : frames[static_cast<std::size_t>(n.parent)];
    if (is_transform(n.kind)) {
      // p_scene = L (F p + f) + o
      const glm::dmat3 linear = base.linear * n.xf.forward_linear;
      frames[i] = {linear, base.linear * n.xf.forward_offset + base.offset, singular_values(linear).x};
      continue;
    }
    frames[i] = base;
    if (!is_primitive(n.kind) || !n.bounds.finite()) continue;
    const double size = feature_size(n) * base.smallest_scale;
    const double magnitude = largest_coordinate(transform_box(n.bounds, base.linear, base.offset));
    const double steps = size / float32_spacing(magnitude);
    if (steps < s.geometry.steps) s.geometry = {static_cast<int>(i), steps, size, magnitude, false};
    const bool eye_sets = float32_spacing(eye_magnitude) > float32_spacing(magnitude);
    const double seen = eye_sets ? eye_magnitude : magnitude;
    const double seen_steps = size / float32_spacing(seen);
    if (seen_steps < s.view.steps) s.view = {static_cast<int>(i), seen_steps, size, seen, eye_sets};
  }
  return s;
}

std::optional<std::string> view_warning(const Scene& scene, const Worst& view) {
  if (!(view.steps < kWarnFeatureSteps)) return std::nullopt;
  const Node& n = scene.nodes[static_cast<std::size_t>(view.node)];
  return format_error(
      n.loc,
      "warning: " + describe(n, view) +
          fmt::format(" (fewer than {:g}), so renders lose precision there: noisy surfaces and rays that stall; "
                      "move the scene{} towards the origin",
                      kWarnFeatureSteps, view.eye ? " and the camera" : ""),
      shorten_path(n.where));
}

}  // namespace

void check_precision(Scene& scene) {
  const Survey s = survey(scene, camera_or_default(scene).eye);
  if (s.geometry.steps < kMinFeatureSteps) {
    const Node& n = scene.nodes[static_cast<std::size_t>(s.geometry.node)];
    throw_input_error(n.loc,
                      describe(n, s.geometry) +
                          fmt::format(", and at least {:g} are needed to represent it; move the scene towards the "
                                      "origin or scale it up",
                                      kMinFeatureSteps),
                      shorten_path(n.where));
  }
  if (auto w = view_warning(scene, s.view)) scene.warnings.push_back(*w);
}

}  // namespace detail

std::optional<std::string> precision_warning(const Scene& scene, const glm::dvec3& eye) {
  return detail::view_warning(scene, detail::survey(scene, eye).view);
}

}  // namespace qtrace::scene
