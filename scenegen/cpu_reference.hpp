#pragma once
// The scene's SDF on the CPU in double precision: the same tree, the same formulas and the same
// evaluation order as the generated GLSL (glsl_emitter.cpp, glsl/sdf/*.glsl), used by tests and
// by ground-truth rendering. Thread-safe (per-thread scratch buffers).
#include <glm/glm.hpp>

#include "scene.hpp"

namespace qtrace::scene {

double sdf(const Scene& scene, const glm::dvec3& p);
// The colour of the closest part, by the rule in glsl_emitter.cpp (leave_color).
glm::dvec3 color(const Scene& scene, const glm::dvec3& p);
// Both at once.
double sdf_and_color(const Scene& scene, const glm::dvec3& p, glm::dvec3* color);

// The primitive and operator formulas, one per GLSL function in glsl/sdf/ (same names).
namespace cpu {
double sd_sphere(const glm::dvec3& p, double r);                                    // exact
double sd_box(const glm::dvec3& p, const glm::dvec3& half_size);                    // exact
double sd_cylinder(const glm::dvec2& radial, double axial, double r, double half_h);  // exact
double sd_cone(const glm::dvec2& radial, double axial, double r1, double r2, double half_h);  // exact
double sd_torus(const glm::dvec2& radial, double axial, double major, double minor);  // exact
double sd_plane(const glm::dvec3& p, const glm::dvec3& unit_normal, double d);      // exact
double op_smin(double a, double b, double k);  // bound (polynomial smooth min)
double op_smax(double a, double b, double k);  // bound
}  // namespace cpu

}  // namespace qtrace::scene
