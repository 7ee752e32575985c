#pragma once
// Closed-form ray intersection for test scenes that are unions of translated spheres, axis-aligned
// boxes and capped cylinders along x, y or z, in double precision, plus the camera ray of the render
// pass (glsl/render.comp), so that GPU images can be checked against exact answers.
//
// Every primitive is convex, so a ray meets it in one closed interval [t_in, t_out]; the union's
// surface points along the ray are the ends of the merged intervals. A ray that touches a primitive
// (tangent to a sphere or cylinder, along a box edge or face plane) meets it in a degenerate or
// face-long interval and counts as a hit: the sets are closed, as a sphere tracer sees them.
#include <vector>

#include <glm/vec3.hpp>

namespace qtrace::test {

struct AnalyticPrimitive {
    enum class Kind { sphere, box, cylinder };

    Kind kind = Kind::sphere;
    glm::dvec3 center{0.0};
    double radius = 0.0;     // sphere, cylinder
    glm::dvec3 size{0.0};    // box: full edge lengths
    double height = 0.0;     // cylinder: full height along its axis
    int axis = 1;            // cylinder: 0 = x, 1 = y, 2 = z

    static AnalyticPrimitive sphere(glm::dvec3 center, double radius);
    static AnalyticPrimitive box(glm::dvec3 center, glm::dvec3 size);
    static AnalyticPrimitive cylinder(glm::dvec3 center, int axis, double radius, double height);
};

struct AnalyticHit {
    bool hit = false;
    double t = 0.0;            // distance along the unit direction (valid if hit)
    glm::dvec3 normal{0.0};    // outward unit normal of the union's surface at the hit (valid if hit)
};

// Nearest t > 0 at which the ray origin + t * unit_dir crosses the boundary of the union: its first
// entry for an origin outside every primitive, the exit of the enclosing merged interval for an
// origin inside the union. unit_dir must have length 1.
AnalyticHit intersect(const std::vector<AnalyticPrimitive>& primitives, glm::dvec3 origin, glm::dvec3 unit_dir);

// Exact signed distance of the union (negative inside), e.g. to check a tracer's hit point.
double signed_distance(const std::vector<AnalyticPrimitive>& primitives, glm::dvec3 p);

// Axis-aligned bounds of the union (no padding).
struct AnalyticBounds {
    glm::dvec3 lo{0.0};
    glm::dvec3 hi{0.0};
    double diagonal() const;  // the "scene size" of the tolerances
};
AnalyticBounds bounds(const std::vector<AnalyticPrimitive>& primitives);

// The camera of the render pass: f = normalize(target - eye), r = normalize(cross(f, up)),
// u = cross(r, f), tan_half_fov = tan(fov_y / 2).
struct CameraBasis {
    glm::dvec3 eye{0.0};
    glm::dvec3 forward{0.0, 0.0, -1.0};
    glm::dvec3 right{1.0, 0.0, 0.0};
    glm::dvec3 up{0.0, 1.0, 0.0};
    double tan_half_fov = 1.0;

    static CameraBasis look_at(glm::dvec3 eye, glm::dvec3 target, glm::dvec3 up, double fov_y_degrees);
    // tan(fov_y / 2) / H: the cone tolerance per unit of t (RenderParams up.w).
    double pixel_radius(int height) const { return tan_half_fov / height; }
};

// Unit direction of the ray through pixel (x, y) of a W x H image, y = 0 the top row:
// sx = (2(x + 0.5)/W - 1) tan(fov_y/2) W/H, sy = (1 - 2(y + 0.5)/H) tan(fov_y/2),
// direction = normalize(f + sx r + sy u). The ray starts at camera.eye.
glm::dvec3 camera_ray(const CameraBasis& camera, int x, int y, int W, int H);

}  // namespace qtrace::test
