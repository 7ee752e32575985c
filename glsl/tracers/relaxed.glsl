// Relaxed (over-relaxed) sphere tracing: Keinert, Schafer, Korndorfer, Ganse, Stamminger, "Enhanced
// Sphere Tracing", STAG 2014, DOI 10.2312/stag.20141233 (the quadric tracing paper calls it
// "relaxed"), with omega = QT_SPEC_RELAX_OMEGA (default 1.6, the value the quadric paper used).
//
// Each iteration tries the over-relaxed step omega * r. The sample taken there is accepted only if
// the unbounding spheres of the two points overlap, delta <= r + r' (Keinert et al., Sec. 3.1): then
// their union covers the segment and no surface lies on it. Otherwise the step falls back to the plain
// sphere step r, re-evaluated at once.
//
// Fall-back variant: "variant B" of docs/tracers.md, "Relaxed sphere tracing" (the quadric paper
// authors' variant, e.g. mkiglics/quadtrace relaxed_sphere_trace.glsl), not Keinert's listing
// (variant A), because
//  * it is what the quadric paper measured, so its comparisons are reproduced like for like;
//  * relaxation stays on for the whole ray: in variant A one failure (typically when grazing a first
//    object) turns the rest of the ray into plain sphere tracing;
//  * every iteration ends at an evaluated, verified point at least as far as the plain sphere step
//    from the same point, so iteration counts compare directly with trace_sphere, and UNCONVERGED
//    rays stop at a sample rather than at a rejected one (Keinert's listing steps back from it).
// The price is one extra evaluation per failed step, which the evaluation counter shows. The loop
// takes one evaluation per trip, the fall-back's on a trip of its own (common.glsl, "One evaluation
// per trip").
// The overlap test uses the signed r': a sample that lands inside the solid (r' < 0) always fails,
// since delta > r there, so accepted points are never behind the surface.
#ifndef QT_TRACERS_RELAXED_GLSL
#define QT_TRACERS_RELAXED_GLSL

#include "common.glsl"

layout(constant_id = QT_SPEC_RELAX_OMEGA) const float qt_relax_omega = 1.6;

TraceResult trace_relaxed(Ray ray, TraceParams params) {
    uint evaluations = 0u;
    float t = params.t_min;
    float r = 0.0;  // sdf at t (from the first trip on)
    bool start = true;       // this trip evaluates the start point t_min
    bool fall_back = false;  // this trip evaluates the plain step r of iteration i
    for (uint i = 0u;;) {
        float delta = start ? 0.0 : r;
        if (!start && !fall_back) {
            if (r < qt_tolerance(params, t)) return qt_result(t, i, evaluations, QT_STATUS_HIT);
            if (i >= params.max_iterations) return qt_result(t, i, evaluations, QT_STATUS_UNCONVERGED);
            float remaining = params.t_max - t;
            if (r > remaining) return qt_result(t, i, evaluations, QT_STATUS_MISS);
            // Over-relaxed step (Keinert et al. 2014, Sec. 3.1), clamped to the end of the segment.
            delta = min(qt_relax_omega * r, remaining);
        }
        float r_next = qt_sample(ray, t + delta, evaluations);
        if (start) {
            start = false;
            r = r_next;
            continue;
        }
        // Spheres do not overlap: the segment may hold a surface. Take the plain step instead (next trip).
        if (!fall_back && delta > r && delta > r + r_next) {
            fall_back = true;
            continue;
        }
        fall_back = false;
        t += delta;
        r = r_next;
        ++i;
    }
    return qt_result(t, 0u, evaluations, QT_STATUS_UNCONVERGED);  // not reached
}

#endif
