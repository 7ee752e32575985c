#include "analytic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include <glm/geometric.hpp>

namespace qtrace::test {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The closed interval [t_in, t_out] in which a ray is inside one convex primitive, with the outward
// normals of the primitive at both ends.
struct Interval {
    double t_in = -kInf;
    glm::dvec3 n_in{0.0};
    double t_out = kInf;
    glm::dvec3 n_out{0.0};
};

glm::dvec3 axis_vector(int axis, double sign) {
    glm::dvec3 v(0.0);
    v[axis] = sign < 0.0 ? -1.0 : 1.0;
    return v;
}

// Roots of a t^2 + 2 b t + c = 0 given the reduced discriminant disc = b^2 - a c >= 0 (computed by
// the caller without cancellation), by the stable form: q = -(b + sgn(b) sqrt(disc)), roots q / a and
// c / q (sgn(0) = +1). Returns them ordered.
std::pair<double, double> stable_roots(double a, double b, double c, double disc) {
    double s = std::sqrt(disc);
    double q = -(b + (b < 0.0 ? -s : s));
    if (q == 0.0) return {0.0, 0.0};  // b = 0 and disc = 0: a double root at 0 (then c = 0)
    double t1 = q / a;
    double t2 = c / q;
    return {std::min(t1, t2), std::max(t1, t2)};
}

std::optional<Interval> sphere_interval(const AnalyticPrimitive& s, glm::dvec3 o, glm::dvec3 d) {
    glm::dvec3 oc = o - s.center;
    double b = glm::dot(oc, d);
    // disc = r^2 - |oc - b d|^2: the squared half-chord, free of the cancellation in b^2 - c
    // (Haines et al., "Precision Improvements for Ray/Sphere Intersection", Ray Tracing Gems 2019).
    glm::dvec3 perp = oc - b * d;
    double disc = s.radius * s.radius - glm::dot(perp, perp);
    if (disc < 0.0) return std::nullopt;
    double len = glm::length(oc);
    double c = (len - s.radius) * (len + s.radius);
    auto [t0, t1] = stable_roots(1.0, b, c, disc);
    Interval iv;
    iv.t_in = t0;
    iv.t_out = t1;
    iv.n_in = glm::normalize(o + t0 * d - s.center);
    iv.n_out = glm::normalize(o + t1 * d - s.center);
    if (s.radius == 0.0) iv.n_in = iv.n_out = -d;
    return iv;
}

// Clips iv to the slab lo <= p[axis] <= hi; a direction component of 0 keeps or rejects the whole ray.
bool clip_slab(Interval& iv, glm::dvec3 o, glm::dvec3 d, int axis, double lo, double hi) {
    if (d[axis] == 0.0) return o[axis] >= lo && o[axis] <= hi;
    double t0 = (lo - o[axis]) / d[axis];
    double t1 = (hi - o[axis]) / d[axis];
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > iv.t_in) {
        iv.t_in = t0;
        iv.n_in = axis_vector(axis, -d[axis]);
    }
    if (t1 < iv.t_out) {
        iv.t_out = t1;
        iv.n_out = axis_vector(axis, d[axis]);
    }
    return iv.t_in <= iv.t_out;
}

std::optional<Interval> box_interval(const AnalyticPrimitive& b, glm::dvec3 o, glm::dvec3 d) {
    Interval iv;
    for (int a = 0; a < 3; ++a) {
        double half = 0.5 * b.size[a];
        if (!clip_slab(iv, o, d, a, b.center[a] - half, b.center[a] + half)) return std::nullopt;
    }
    return iv;
}

std::optional<Interval> cylinder_interval(const AnalyticPrimitive& cyl, glm::dvec3 o, glm::dvec3 d) {
    int a = cyl.axis;
    int u = (a + 1) % 3;
    int v = (a + 2) % 3;
    double ou = o[u] - cyl.center[u];
    double ov = o[v] - cyl.center[v];
    double du = d[u];
    double dv = d[v];
    Interval iv;
    // Infinite cylinder u^2 + v^2 <= r^2: A t^2 + 2 B t + C = 0 in the (u, v) plane.
    double A = du * du + dv * dv;
    double rho = std::sqrt(ou * ou + ov * ov);
    if (A == 0.0) {
        if (rho > cyl.radius) return std::nullopt;  // parallel to the axis, outside
    } else {
        double B = ou * du + ov * dv;
        double C = (rho - cyl.radius) * (rho + cyl.radius);
        // B^2 - A C = A r^2 - (ou dv - ov du)^2 (Lagrange's identity): no cancellation.
        double cross = ou * dv - ov * du;
        double disc = A * cyl.radius * cyl.radius - cross * cross;
        if (disc < 0.0) return std::nullopt;
        auto [t0, t1] = stable_roots(A, B, C, disc);
        auto radial = [&](double t) {
            glm::dvec3 n = o + t * d - cyl.center;
            n[a] = 0.0;
            double len = glm::length(n);
            return len > 0.0 ? n / len : -d;
        };
        iv.t_in = t0;
        iv.n_in = radial(t0);
        iv.t_out = t1;
        iv.n_out = radial(t1);
    }
    double half = 0.5 * cyl.height;
    if (!clip_slab(iv, o, d, a, cyl.center[a] - half, cyl.center[a] + half)) return std::nullopt;
    return iv;
}

std::optional<Interval> primitive_interval(const AnalyticPrimitive& p, glm::dvec3 o, glm::dvec3 d) {
    switch (p.kind) {
        case AnalyticPrimitive::Kind::sphere: return sphere_interval(p, o, d);
        case AnalyticPrimitive::Kind::box: return box_interval(p, o, d);
        case AnalyticPrimitive::Kind::cylinder: return cylinder_interval(p, o, d);
    }
    return std::nullopt;
}

double primitive_distance(const AnalyticPrimitive& p, glm::dvec3 x) {
    glm::dvec3 q = x - p.center;
    switch (p.kind) {
        case AnalyticPrimitive::Kind::sphere: return glm::length(q) - p.radius;
        case AnalyticPrimitive::Kind::box: {
            glm::dvec3 e = glm::abs(q) - 0.5 * p.size;
            double inside = std::min(std::max(e.x, std::max(e.y, e.z)), 0.0);
            return glm::length(glm::max(e, glm::dvec3(0.0))) + inside;
        }
        case AnalyticPrimitive::Kind::cylinder: {
            int a = p.axis;
            double radial = std::sqrt(q[(a + 1) % 3] * q[(a + 1) % 3] + q[(a + 2) % 3] * q[(a + 2) % 3]);
            double er = radial - p.radius;
            double ea = std::abs(q[a]) - 0.5 * p.height;
            double inside = std::min(std::max(er, ea), 0.0);
            return std::hypot(std::max(er, 0.0), std::max(ea, 0.0)) + inside;
        }
    }
    return kInf;
}

}  // namespace

AnalyticPrimitive AnalyticPrimitive::sphere(glm::dvec3 center, double radius) {
    AnalyticPrimitive p;
    p.kind = Kind::sphere;
    p.center = center;
    p.radius = radius;
    return p;
}

AnalyticPrimitive AnalyticPrimitive::box(glm::dvec3 center, glm::dvec3 size) {
    AnalyticPrimitive p;
    p.kind = Kind::box;
    p.center = center;
    p.size = size;
    return p;
}

AnalyticPrimitive AnalyticPrimitive::cylinder(glm::dvec3 center, int axis, double radius, double height) {
    AnalyticPrimitive p;
    p.kind = Kind::cylinder;
    p.center = center;
    p.axis = axis;
    p.radius = radius;
    p.height = height;
    return p;
}

AnalyticHit intersect(const std::vector<AnalyticPrimitive>& primitives, glm::dvec3 origin, glm::dvec3 unit_dir) {
    std::vector<Interval> intervals;
    intervals.reserve(primitives.size());
    for (const AnalyticPrimitive& p : primitives) {
        if (auto iv = primitive_interval(p, origin, unit_dir); iv && iv->t_out > 0.0) intervals.push_back(*iv);
    }
    std::sort(intervals.begin(), intervals.end(),
              [](const Interval& x, const Interval& y) { return x.t_in < y.t_in; });

    // Intervals that end at t <= 0 were dropped. Merge the first one with every later one that
    // overlaps or touches it: the ray is inside the union on the merged interval, so the answer is
    // its entry if that lies ahead, else its exit (the origin is inside the union).
    if (intervals.empty()) return AnalyticHit{};
    Interval merged = intervals[0];
    for (std::size_t i = 1; i < intervals.size() && intervals[i].t_in <= merged.t_out; ++i) {
        if (intervals[i].t_out > merged.t_out) {
            merged.t_out = intervals[i].t_out;
            merged.n_out = intervals[i].n_out;
        }
    }
    if (merged.t_in > 0.0) return AnalyticHit{true, merged.t_in, merged.n_in};
    return AnalyticHit{true, merged.t_out, merged.n_out};
}

double signed_distance(const std::vector<AnalyticPrimitive>& primitives, glm::dvec3 p) {
    double d = kInf;
    for (const AnalyticPrimitive& prim : primitives) d = std::min(d, primitive_distance(prim, p));
    return d;
}

double AnalyticBounds::diagonal() const { return glm::length(hi - lo); }

AnalyticBounds bounds(const std::vector<AnalyticPrimitive>& primitives) {
    AnalyticBounds b;
    if (primitives.empty()) return b;
    b.lo = glm::dvec3(kInf);
    b.hi = glm::dvec3(-kInf);
    for (const AnalyticPrimitive& p : primitives) {
        glm::dvec3 half(0.0);
        switch (p.kind) {
            case AnalyticPrimitive::Kind::sphere: half = glm::dvec3(p.radius); break;
            case AnalyticPrimitive::Kind::box: half = 0.5 * p.size; break;
            case AnalyticPrimitive::Kind::cylinder:
                half = glm::dvec3(p.radius);
                half[p.axis] = 0.5 * p.height;
                break;
        }
        b.lo = glm::min(b.lo, p.center - half);
        b.hi = glm::max(b.hi, p.center + half);
    }
    return b;
}

CameraBasis CameraBasis::look_at(glm::dvec3 eye, glm::dvec3 target, glm::dvec3 up, double fov_y_degrees) {
    CameraBasis c;
    c.eye = eye;
    c.forward = glm::normalize(target - eye);
    c.right = glm::normalize(glm::cross(c.forward, up));
    c.up = glm::cross(c.right, c.forward);
    c.tan_half_fov = std::tan(0.5 * fov_y_degrees * (std::numbers::pi / 180.0));
    return c;
}

glm::dvec3 camera_ray(const CameraBasis& camera, int x, int y, int W, int H) {
    double sx = (2.0 * (x + 0.5) / W - 1.0) * camera.tan_half_fov * (static_cast<double>(W) / H);
    double sy = (1.0 - 2.0 * (y + 0.5) / H) * camera.tan_half_fov;
    return glm::normalize(camera.forward + sx * camera.right + sy * camera.up);
}

}  // namespace qtrace::test
