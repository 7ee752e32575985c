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
// interior. So before its first step phase 1 asks whether the start point is a hit. The field's bound
// answers "no" for free where it can: the stored-distance step d_c - |p - p_c| (or the distance to the
// grid's box) is a lower bound of the SDF, so once it reaches eps(t_min) the start is no hit. Otherwise
// configuration (i) evaluates the exact SDF there (one counted evaluation) and configuration (ii) the
// interpolated field (its own surface; no SDF evaluation): a value under eps(t_min) is a HIT at t_min
// with 0 iterations. A ray whose phase 1 takes no step needs no test: its phase 2 starts at t_min.
#ifndef QT_TRACERS_QUADRIC_GLSL
#define QT_TRACERS_QUADRIC_GLSL

#include "common.glsl"
#include "enhanced.glsl"

struct QuadricPhase {
    float t;
    uint iterations;
    uint evaluations;  // SDF evaluations of the start test (configuration (i) only)
    bool missed;       // left [t_min, t_max] during phase 1
    bool inside;       // the start point is a hit (see the start test above)
};

// The field's step at p, and in `lower` a lower bound of the SDF there.
float quadric_field_step(vec3 p, Ray ray, out float lower) {
    float outside = field_box_distance(p);
    float step = outside;
    lower = outside;
    if (outside <= 0.0) {
        FieldSample s = field_nearest(p);
        step = s.d - distance(p, s.pivot);
        lower = step;
        if (s.valid) {
            float unit = field_quadric_unit(s.d);
            step = max(step, unit * quadric_step(s.k, s.n, (p - s.pivot) / unit, ray.d));
        }
    }
    return step;
}

// exact: configuration (i), which may evaluate the exact SDF; else (ii), which reads only the field.
QuadricPhase quadric_phase(Ray ray, TraceParams params, bool exact) {
    QuadricPhase ph;
    ph.t = params.t_min;
    ph.iterations = 0u;
    ph.evaluations = 0u;
    ph.missed = false;
    ph.inside = false;
    float h = field_params.lo.w;
    if (params.max_iterations == 0u) return ph;
    float lower;
    float step = quadric_field_step(ray.o + ph.t * ray.d, ray, lower);
    // At the start point only: where the field cannot rule out being inside the solid, one exact test.
    // It comes before the loop, so that a device that runs every branch (lavapipe) pays for it once
    // per ray rather than once per field step.
    if (step >= max(field_params.tuning.z * h, qt_tolerance(params, ph.t)) && !(lower >= qt_tolerance(params, ph.t))) {
        float r0 = exact ? qt_sample(ray, ph.t, ph.evaluations) : field_distance(ray.o + ph.t * ray.d);
        if (r0 < qt_tolerance(params, ph.t)) {
            ph.inside = true;
            return ph;
        }
    }
    for (;;) {
        if (!(step >= max(field_params.tuning.z * h, qt_tolerance(params, ph.t)))) break;
        if (step > params.t_max - ph.t) {
            ph.missed = true;
            break;
        }
        ph.t += step;
        ph.iterations += 1u;
        if (ph.iterations >= params.max_iterations) break;
        step = quadric_field_step(ray.o + ph.t * ray.d, ray, lower);
    }
    return ph;
}

TraceResult trace_quadric(Ray ray, TraceParams params) {
    QuadricPhase ph = quadric_phase(ray, params, true);
    if (ph.inside) return qt_result(ph.t, 0u, ph.evaluations, QT_STATUS_HIT);
    if (ph.missed) return qt_result(ph.t, ph.iterations, ph.evaluations, QT_STATUS_MISS);
    TraceParams rest = params;
    rest.t_min = ph.t;
    rest.max_iterations = params.max_iterations - ph.iterations;
    TraceResult r = trace_enhanced(ray, rest);
    r.iterations += ph.iterations;
    r.evaluations += ph.evaluations;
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
