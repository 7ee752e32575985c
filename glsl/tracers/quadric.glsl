// Quadric tracing: Balint & Kiglics, "Quadric Tracing: A Geometric Method for Accelerated Sphere
// Tracing of Implicit Surfaces", Acta Cybernetica 2021, Sec. 6, in its two configurations:
//   trace_quadric        (i)  quadric and stored-distance steps through the field, then enhanced sphere
//                             tracing on the exact SDF with the remaining iteration budget;
//   trace_quadric_field  (ii) the same first phase, then sphere tracing of the trilinearly
//                             interpolated stored distances: the field replaces the SDF entirely.
//
// Phase 1, at each point p of the ray: query the nearest grid point p_c (field_nearest); two safe
// steps are available and the larger is taken (paper Sec. 6):
//   * the stored-distance step d_c - |p - p_c| (1-Lipschitz: no surface within it of p; unlike the
//     authors' code, which uses the half-diagonal of a unit cell and then discards this step);
//   * the quadric step: the distance the ray stays in the quadric's empty side (quadric_step), in the
//     quadric's length unit (field_quadric_unit).
// Phase 1 ends when that step is shorter than the threshold (FieldParams.tuning.z cells, and never
// below the cone tolerance): near the surface, where the field's steps become short. A phase-1 step
// is an iteration with no SDF evaluation (one field read). Outside the grid's box the step is the
// distance to the box, which holds the whole solid.
// Both configurations share the iteration budget and the conventions of common.glsl.
//
// Start point (common.glsl: a ray that starts inside the solid hits at t_min): phase 1 would otherwise
// march through the solid, since a grid point inside it has a quadric whose empty side is the solid's
// interior. So before its first step phase 1 decides whether the start point is inside. The field's
// bound answers "no" where it can: the stored-distance step d_c - |p - p_c| (or the distance to the
// grid's box) is a lower bound of the SDF, so once it reaches eps(t_min) the start is no hit. Otherwise:
// * configuration (i) reads the side from the field: a start point with a positive quadric step lies
//   in that quadric's empty side, which is connected, holds no surface and has the grid point on its
//   boundary, so the SDF there has the sign of d_c (inside: a HIT at t_min with 0 iterations; d_c = 0:
//   phase 1 takes no step and phase 2 samples t_min). A start point with no positive quadric step has
//   only the stored-distance step, which is below eps(t_min) there, so phase 1 takes no step anyway.
//   This costs no SDF evaluation, so the first field step can sit in the phase-1 loop, where lavapipe
//   skips it for SIMD groups that have no ray in the box (docs/tracers.md, "A start point inside the
//   solid");
// * configuration (ii) evaluates the interpolated field there (its own surface; no SDF evaluation): a
//   value under eps(t_min) is a HIT at t_min with 0 iterations.
// A ray whose phase 1 takes no step needs no test: its phase 2 starts at t_min.
#ifndef QT_TRACERS_QUADRIC_GLSL
#define QT_TRACERS_QUADRIC_GLSL

#include "common.glsl"
#include "enhanced.glsl"

struct QuadricPhase {
    float t;
    uint iterations;
    bool missed;       // left [t_min, t_max] during phase 1
    bool inside;       // the start point is inside the solid: a hit (see the start point above)
};

// The field's step at p; in `lower` a lower bound of the SDF there; in `side` the sign of the SDF at p
// where the field gives it: +1 outside the solid, -1 inside, 0 not known (see the start point above).
float quadric_field_step(vec3 p, Ray ray, out float lower, out float side) {
    float outside = field_box_distance(p);
    float step = outside;
    lower = outside;
    if (outside <= 0.0) {
        FieldSample s = field_nearest(p);
        step = s.d - distance(p, s.pivot);
        lower = step;
        if (s.valid) {
            float unit = field_quadric_unit(s.d);
            float q = unit * quadric_step(s.k, s.n, (p - s.pivot) / unit, ray.d);
            side = lower > 0.0 ? 1.0 : (q > 0.0 ? sign(s.d) : 0.0);
            return max(step, q);
        }
    }
    side = lower > 0.0 ? 1.0 : 0.0;
    return step;
}

// exact: configuration (i), which reads the start point's side from the field; else (ii), which tests
// the start point on the interpolated field.
QuadricPhase quadric_phase(Ray ray, TraceParams params, bool exact) {
    QuadricPhase ph;
    ph.t = params.t_min;
    ph.iterations = 0u;
    ph.missed = false;
    ph.inside = false;
    float h = field_params.lo.w;
    if (params.max_iterations == 0u) return ph;
    float lower, side, step;
    if (!exact) {
        // Configuration (ii): 8 field reads at the start point only. They come before the loop, so that a
        // device that runs every branch (lavapipe) pays for them once per ray rather than once per step.
        step = quadric_field_step(ray.o + ph.t * ray.d, ray, lower, side);
        if (step >= max(field_params.tuning.z * h, qt_tolerance(params, ph.t)) && !(lower >= qt_tolerance(params, ph.t))) {
            if (field_distance(ray.o + ph.t * ray.d) < qt_tolerance(params, ph.t)) {
                ph.inside = true;
                return ph;
            }
        }
    }
    for (;;) {
        if (exact || ph.iterations > 0u) step = quadric_field_step(ray.o + ph.t * ray.d, ray, lower, side);
        float threshold = max(field_params.tuning.z * h, qt_tolerance(params, ph.t));
        if (exact && ph.iterations == 0u && step >= threshold && !(lower >= qt_tolerance(params, ph.t))) {
            ph.inside = side < 0.0;
            if (side <= 0.0) break;
        }
        if (!(step >= threshold)) break;
        if (step > params.t_max - ph.t) {
            ph.missed = true;
            break;
        }
        ph.t += step;
        ph.iterations += 1u;
        if (ph.iterations >= params.max_iterations) break;
    }
    return ph;
}

TraceResult trace_quadric(Ray ray, TraceParams params) {
    QuadricPhase ph = quadric_phase(ray, params, true);
    if (ph.inside) return qt_result(ph.t, 0u, 0u, QT_STATUS_HIT);
    if (ph.missed) return qt_result(ph.t, ph.iterations, 0u, QT_STATUS_MISS);
    TraceParams rest = params;
    rest.t_min = ph.t;
    rest.max_iterations = params.max_iterations - ph.iterations;
    TraceResult r = trace_enhanced(ray, rest);
    r.iterations += ph.iterations;
    return r;
}

// Sphere tracing of the interpolated field (paper: "entirely replacing the SDF and tracing an
// interpolated surface"). No SDF evaluation at all; the surface is the field's, so detail finer
// than a cell is lost, as the paper notes.
TraceResult trace_quadric_field(Ray ray, TraceParams params) {
    QuadricPhase ph = quadric_phase(ray, params, false);
    if (ph.inside) return qt_result(ph.t, 0u, 0u, QT_STATUS_HIT);
    if (ph.missed) return qt_result(ph.t, ph.iterations, 0u, QT_STATUS_MISS);
    float t = ph.t;
    for (uint i = ph.iterations;; ++i) {
        float r = field_distance(ray.o + t * ray.d);
        if (r < qt_tolerance(params, t)) return qt_result(t, i, 0u, QT_STATUS_HIT);
        if (i >= params.max_iterations) return qt_result(t, i, 0u, QT_STATUS_UNCONVERGED);
        if (r > params.t_max - t) return qt_result(t, i, 0u, QT_STATUS_MISS);
        t += r;
    }
    return qt_result(t, 0u, 0u, QT_STATUS_UNCONVERGED);  // not reached
}

#endif
