// Sphere tracing: Hart, "Sphere tracing: a geometric method for the antialiased ray tracing of
// implicit surfaces", The Visual Computer 12(10):527-545, 1996, DOI 10.1007/s003710050084.
//
// From a point at distance r from the surface (r = sdf, 1-Lipschitz), the open ball of radius r holds
// no surface, so the ray may advance by r. Conventions (tolerance, status, counting): common.glsl.
#ifndef QT_TRACERS_SPHERE_GLSL
#define QT_TRACERS_SPHERE_GLSL

#include "common.glsl"

TraceResult trace_sphere(Ray ray, TraceParams params) {
    uint evaluations = 0u;
    float t = params.t_min;
    for (uint i = 0u;; ++i) {
        float r = qt_sample(ray, t, evaluations);
        // Hart 1996: converged once the distance is below the (cone) tolerance.
        if (r < qt_tolerance(params, t)) return qt_result(t, i, evaluations, QT_STATUS_HIT);
        if (i >= params.max_iterations) return qt_result(t, i, evaluations, QT_STATUS_UNCONVERGED);
        // The step r is safe; if it already leaves the box, nothing is hit before t_max.
        if (r > params.t_max - t) return qt_result(t, i, evaluations, QT_STATUS_MISS);
        t += r;
    }
    return qt_result(t, 0u, evaluations, QT_STATUS_UNCONVERGED);  // not reached
}

#endif
