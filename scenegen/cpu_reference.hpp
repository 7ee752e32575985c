#pragma once
// The scene's SDF on the CPU in double precision: the same tree, the same formulas and the same
// evaluation order as the generated GLSL (glsl_emitter.cpp, glsl/sdf/*.glsl), used by tests and
// by ground-truth rendering. Thread-safe (per-thread scratch buffers).
#include <algorithm>
#include <cmath>

#include <glm/glm.hpp>

#include "scene.hpp"

namespace qtrace::scene {

double sdf(const Scene& scene, const glm::dvec3& p);
// The colour of the closest part, by the rule in glsl_emitter.cpp (leave_color).
glm::dvec3 color(const Scene& scene, const glm::dvec3& p);
// Both at once.
double sdf_and_color(const Scene& scene, const glm::dvec3& p, glm::dvec3* color);

// The primitive and operator formulas, one per GLSL function in glsl/sdf/ (same names), written in
// the same order of operations. Inline: the pruning build evaluates them millions of times.
// Exact distances, except op_smin / op_smax (polynomial smooth min / max), which are bounds.
namespace cpu {

inline double sd_sphere(const glm::dvec3& p, double r) { return glm::length(p) - r; }

inline double sd_box(const glm::dvec3& p, const glm::dvec3& b) {
  const glm::dvec3 q = glm::abs(p) - b;
  return glm::length(glm::max(q, 0.0)) + std::min(std::max(q.x, std::max(q.y, q.z)), 0.0);
}

inline double sd_cylinder(const glm::dvec2& radial, double axial, double r, double hh) {
  const glm::dvec2 d(glm::length(radial) - r, std::abs(axial) - hh);
  return std::min(std::max(d.x, d.y), 0.0) + glm::length(glm::max(d, 0.0));
}

inline double sd_cone(const glm::dvec2& radial, double axial, double r1, double r2, double hh) {
  const double rho = glm::length(radial);
  const double bottom = glm::length(glm::dvec2(std::max(rho - r1, 0.0), axial + hh));
  const double top = glm::length(glm::dvec2(std::max(rho - r2, 0.0), axial - hh));
  const glm::dvec2 e(r2 - r1, 2.0 * hh);
  const glm::dvec2 w(rho - r1, axial + hh);
  const double t = std::min(std::max(glm::dot(w, e) / glm::dot(e, e), 0.0), 1.0);
  const double side = glm::length(w - e * t);
  const double d = std::min(std::min(bottom, top), side);
  const bool inside = std::abs(axial) < hh && e.x * w.y - e.y * w.x > 0.0;
  return inside ? -d : d;
}

inline double sd_torus(const glm::dvec2& radial, double axial, double ring, double tube) {
  return glm::length(glm::dvec2(glm::length(radial) - ring, axial)) - tube;
}

inline double sd_plane(const glm::dvec3& p, const glm::dvec3& n, double d) { return glm::dot(p, n) - d; }

inline double op_smin(double a, double b, double k) {
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}

inline double op_smax(double a, double b, double k) {
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::max(a, b) + h * h * k * 0.25;
}

}  // namespace cpu

}  // namespace qtrace::scene
