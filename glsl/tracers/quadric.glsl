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
#ifndef QT_TRACERS_QUADRIC_GLSL
#define QT_TRACERS_QUADRIC_GLSL

#include "common.glsl"
#include "enhanced.glsl"

struct QuadricPhase {
    float t;
    uint iterations;
    bool missed;  // left [t_min, t_max] during phase 1
};

QuadricPhase quadric_phase(Ray ray, TraceParams params) {
    QuadricPhase ph;
    ph.t = params.t_min;
    ph.iterations = 0u;
    ph.missed = false;
    float h = field_params.lo.w;
    while (ph.iterations < params.max_iterations) {
        vec3 p = ray.o + ph.t * ray.d;
        float outside = field_box_distance(p);
        float step = outside;
        if (outside <= 0.0) {
            FieldSample s = field_nearest(p);
            step = s.d - distance(p, s.pivot);
            if (s.valid) {
                float unit = field_quadric_unit(s.d);
                step = max(step, unit * quadric_step(s.k, s.n, (p - s.pivot) / unit, ray.d));
            }
        }
        if (!(step >= max(field_params.tuning.z * h, qt_tolerance(params, ph.t)))) break;
        if (step > params.t_max - ph.t) {
            ph.missed = true;
            break;
        }
        ph.t += step;
        ph.iterations += 1u;
    }
    return ph;
}

TraceResult trace_quadric(Ray ray, TraceParams params) {
    QuadricPhase ph = quadric_phase(ray, params);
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
    QuadricPhase ph = quadric_phase(ray, params);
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
