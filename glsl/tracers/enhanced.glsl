// Enhanced sphere tracing: Balint & Valasek, "Accelerating Sphere Tracing", Eurographics 2018 Short
// Papers, DOI 10.2312/egs.20181037, with omega = QT_SPEC_ENHANCED_OMEGA (default 0.95, the value the
// quadric paper used).
//
// Planar step prediction: assume the surface is locally a plane. With r_i = sdf(t_i), the previous
// step d_i = t_i - t_{i-1} and r_{i-1} = sdf(t_{i-1}), the slope of the distance along the ray is
// s = (r_{i-1} - r_i) / d_i (1 head-on, 0 parallel, -1 moving straight away); the step after which the
// next unbounding sphere just touches the current one is d* = 2 r_i / (1 + s). Reduced by omega:
//     d_{i+1} = r_i * (1 + omega * ratio),  ratio = (1 - s) / (1 + s)
//                                                 = (d_i + r_i - r_{i-1}) / (d_i - r_i + r_{i-1}).
// The sample at the predicted point is accepted if the two unbounding spheres overlap,
// d_{i+1} <= r_i + r_{i+1}; otherwise the tracer falls back to the plain step d_{i+1} = r_i and
// re-evaluates (one extra evaluation).
//
// Robustness (deliberately unlike the authors' code; docs/tracers.md, "Enhanced sphere tracing"):
//  * First step: there is no r_{-1}, d_0 (0/0 with zeros): it is the plain sphere step r_0.
//  * Ratio clamp: the ratio is clamped to [0, QT_ENHANCED_MAX_RATIO]. Numerator and denominator are
//    >= 0 for a 1-Lipschitz sdf, so the lower clamp only absorbs rounding and non-Lipschitz scenes;
//    there is no artificial lower bound (mkiglics/quadtrace clamps at 0.6, which makes every step at
//    least 1.57 r and behaves like relaxed tracing head-on). A denominator <= 0 (moving straight away)
//    takes the upper clamp without dividing.
//  * Step clamp: the predicted step never goes past t_max.
//  * After a fall-back, the next prediction uses the step actually taken and its two samples.
// The loop takes one evaluation per trip, the fall-back's on a trip of its own (common.glsl, "One
// evaluation per trip").
#ifndef QT_TRACERS_ENHANCED_GLSL
#define QT_TRACERS_ENHANCED_GLSL

#include "common.glsl"

layout(constant_id = QT_SPEC_ENHANCED_OMEGA) const float qt_enhanced_omega = 0.95;

// Upper clamp of (1 - s) / (1 + s): the predicted step is at most r * (1 + omega * 4) = 4.8 r
// (reached at s = -3/5). A prediction that fails costs one extra evaluation; the clamp bounds how far
// a prediction made while receding from one surface reaches towards the next. On the paper scenes
// (160 x 120, 64 steps) clamps from 1 to 1e9 changed mean iterations and evaluations by < 2 %.
#define QT_ENHANCED_MAX_RATIO 4.0

TraceResult trace_enhanced(Ray ray, TraceParams params) {
    uint evaluations = 0u;
    float t = params.t_min;
    float r = 0.0;  // sdf at t (from the first trip on)
    float r_prev = 0.0;  // sdf at the previous accepted point (valid for i > 0)
    float d_prev = 0.0;  // previous step actually taken (valid for i > 0)
    bool start = true;       // this trip evaluates the start point t_min
    bool fall_back = false;  // this trip evaluates the plain step r of iteration i
    for (uint i = 0u;;) {
        float delta = start ? 0.0 : r;  // the first step, and a fall-back: the plain sphere step
        if (!start && !fall_back) {
            if (r < qt_tolerance(params, t)) return qt_result(t, i, evaluations, QT_STATUS_HIT);
            if (i >= params.max_iterations) return qt_result(t, i, evaluations, QT_STATUS_UNCONVERGED);
            float remaining = params.t_max - t;
            if (r > remaining) return qt_result(t, i, evaluations, QT_STATUS_MISS);
            if (i > 0u) {
                // Balint & Valasek 2018, Sec. 3: planar prediction with the omega reduction.
                float num = d_prev + r - r_prev;
                float den = d_prev - r + r_prev;
                float ratio = QT_ENHANCED_MAX_RATIO;
                if (den * QT_ENHANCED_MAX_RATIO > num) ratio = max(num / den, 0.0);  // den > 0 here
                delta = min(r * (1.0 + qt_enhanced_omega * ratio), remaining);
            }
        }
        float r_next = qt_sample(ray, t + delta, evaluations);
        if (start) {
            start = false;
            r = r_next;
            continue;
        }
        // Balint & Valasek 2018: if the unbounding spheres do not overlap, fall back to r (next trip).
        if (!fall_back && delta > r && delta > r + r_next) {
            fall_back = true;
            continue;
        }
        fall_back = false;
        r_prev = r;
        d_prev = delta;
        t += delta;
        r = r_next;
        ++i;
    }
    return qt_result(t, 0u, evaluations, QT_STATUS_UNCONVERGED);  // not reached
}

#endif
