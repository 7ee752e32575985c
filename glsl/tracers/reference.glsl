// Ground truth: plain sphere tracing (Hart 1996) with a large step budget and a tight tolerance, as
// the quadric tracing paper made its ground truth ("sphere tracing the scene for a thousand
// iterations", Sec. 5). In float64 (dvec3 positions, `double sdf(dvec3)`) when QTRACE_FLOAT64 is
// defined, in float32 otherwise. Status, counting and TraceResult as in common.glsl; t is rounded to
// float only when returned.
//
// * Step budget: max(params.max_iterations, QT_REFERENCE_MIN_ITERATIONS = 1000).
// * Tolerance, float64: eps_ref(t) = max(t * pixel_radius / 65536, 1e-9 * scene_size).
//   Sphere tracing stops outside the surface at distance < eps_ref, so the depth error is about
//   eps_ref / cos(incidence): at 128 px and t = 2 scene sizes, eps_ref ~ 1e-7 scene sizes, and the
//   depth error stays below 1e-5 scene sizes down to cos = 0.01. Measured against the closed-form
//   intersector (tests/support/analytic.hpp) at 128 x 128: at most 4e-6 scene sizes; 1.2e-5 with a
//   distant, narrow camera (t ~ 30 scene sizes), where the float32 camera ray dominates.
// * Tolerance, float32: eps_ref(t) = max(t * max(pixel_radius / 65536, 5e-7), 5e-7 * scene_size).
//   The t-relative term (about 4 ULP of t) keeps steps representable: below ULP(t) / 2, t += r no
//   longer moves and the ray would stall until the budget runs out; the size-relative term (about 4
//   ULP of coordinates of the order of the scene size) stays above float32 evaluation noise.
//   Measured: at most 3e-5 scene sizes at 128 x 128, 2e-4 with the distant camera above: the 1e-4
//   target needs the float64 variant there.
#ifndef QT_TRACERS_REFERENCE_GLSL
#define QT_TRACERS_REFERENCE_GLSL

#include "common.glsl"

#define QT_REFERENCE_MIN_ITERATIONS 1000u
#define QT_REFERENCE_CONE_FRACTION (1.0 / 65536.0)

#ifdef QTRACE_FLOAT64

#define QT_REFERENCE_FLOOR_REL 1.0e-9

TraceResult trace_reference(Ray ray, TraceParams params) {
    uint max_iterations = max(params.max_iterations, QT_REFERENCE_MIN_ITERATIONS);
    dvec3 o = dvec3(ray.o);
    dvec3 d = normalize(dvec3(ray.d));  // re-normalised in float64
    double t = double(params.t_min);
    double t_max = double(params.t_max);
    double cone = double(QT_REFERENCE_CONE_FRACTION) * double(params.pixel_radius);
    double eps_floor = max(double(QT_REFERENCE_FLOOR_REL) * double(params.scene_size), 1.0e-300LF);
    uint evaluations = 1u;
    double r = sdf(o + t * d);
    for (uint i = 0u;; ++i) {
        if (r < max(t * cone, eps_floor)) return qt_result(float(t), i, evaluations, QT_STATUS_HIT);
        if (i >= max_iterations) return qt_result(float(t), i, evaluations, QT_STATUS_UNCONVERGED);
        if (r > t_max - t) return qt_result(float(t), i, evaluations, QT_STATUS_MISS);
        t += r;
        evaluations += 1u;
        r = sdf(o + t * d);
    }
    return qt_result(float(t), 0u, evaluations, QT_STATUS_UNCONVERGED);  // not reached
}

#else

#define QT_REFERENCE_FLOOR_REL 5.0e-7
#define QT_REFERENCE_ULP_REL 5.0e-7

TraceResult trace_reference(Ray ray, TraceParams params) {
    uint max_iterations = max(params.max_iterations, QT_REFERENCE_MIN_ITERATIONS);
    float cone = max(QT_REFERENCE_CONE_FRACTION * params.pixel_radius, QT_REFERENCE_ULP_REL);
    float eps_floor = max(QT_REFERENCE_FLOOR_REL * params.scene_size, QT_FLT_MIN);
    uint evaluations = 0u;
    float t = params.t_min;
    float r = qt_sample(ray, t, evaluations);
    for (uint i = 0u;; ++i) {
        if (r < max(t * cone, eps_floor)) return qt_result(t, i, evaluations, QT_STATUS_HIT);
        if (i >= max_iterations) return qt_result(t, i, evaluations, QT_STATUS_UNCONVERGED);
        if (r > params.t_max - t) return qt_result(t, i, evaluations, QT_STATUS_MISS);
        t += r;
        r = qt_sample(ray, t, evaluations);
    }
    return qt_result(t, 0u, evaluations, QT_STATUS_UNCONVERGED);  // not reached
}

#endif

#endif
