// Shared types and conventions of every ray tracer in glsl/tracers/ (docs/tracers.md).
//
// Each tracer is one file with one function of one signature (STYLE.md item 9):
//     TraceResult trace_X(Ray ray, TraceParams params)
// The file that includes a tracer must first declare the scene: `float sdf(vec3 p)`, a signed
// distance bound that is 1-Lipschitz (exact or an underestimate), plus `double sdf(dvec3 p)` for the
// float64 reference. render.comp includes scene_api.glsl before the tracers.
//
// Conventions (the same for all tracers):
// * Ray parameter t is the distance from ray.o along the unit direction ray.d (the eye for camera
//   rays). The tracer marches t over [params.t_min, params.t_max] (the ray's segment inside the
//   scene's bounding box, clipped by the far limit; render.comp computes them).
// * Tolerance: the pixel cone of Hart 1996 / Keinert et al. 2014, eps(t) = t * pixel_radius, with the
//   apex at the ray origin: t_min only says where marching starts and does not move the apex. It is
//   floored at QT_EPS_FLOOR_REL * scene_size so that a ray that starts at (or next to) the eye still
//   terminates and float32 evaluation noise (about 1e-7 of the coordinates) stays below it.
// * Status: QT_STATUS_HIT when the signed distance at an accepted point falls under eps(t) (negative
//   values included: a ray that starts inside the solid hits at t_min); QT_STATUS_MISS when the next
//   guaranteed-safe step (the distance itself) would take t past t_max, i.e. the ray leaves the box
//   without meeting the surface; QT_STATUS_UNCONVERGED when max_iterations steps were taken without
//   either. Steps always use the signed distance, never |distance|.
// * Counting: one iteration = one step taken along the ray (0 for a ray that hits at t_min). One
//   evaluation = one call of the scene SDF, whatever it is for (the sample at t_min, the sample after
//   every step, and samples at rejected over-relaxed / predicted positions). Evaluations made by the
//   caller afterwards (normals, colour) are not counted.
// * TraceResult.t is the last accepted point: the hit point on HIT, the stopping point on
//   UNCONVERGED, and the last point inside the box on MISS.
// * One evaluation per trip: a tracer's loop evaluates the SDF at one place in its body, and a step
//   that needs a second evaluation (a fall-back) takes a second trip. A device that runs SIMD lanes
//   in lockstep runs a call in a branch for every lane, whether any lane takes the branch or not
//   (lavapipe does, for every branch): a fall-back written as an `if` with its own evaluation then
//   costs a full evaluation in every iteration of every ray (docs/tracers.md, "What a frame costs on
//   lavapipe"). The points evaluated, their order and the counts are the same either way.
// * The start point too is evaluated in the loop, on its first trip. Lavapipe runs a shader's code
//   outside loops for every lane, even one whose ray misses the box and never calls the tracer, but
//   it ends a loop once no lane needs another trip: an evaluation before the loop costs every pixel
//   one evaluation, one in the loop only the SIMD groups that have a ray to march.
#ifndef QT_TRACERS_COMMON_GLSL
#define QT_TRACERS_COMMON_GLSL

struct Ray {
    vec3 o;  // origin
    vec3 d;  // unit direction
};

struct TraceParams {
    float t_min;          // start of the segment to march (>= 0)
    float t_max;          // end of the segment: AABB exit or far limit, whichever comes first
    float pixel_radius;   // cone slope: tolerance per unit of t (tan(fov_y / 2) / H for a camera ray)
    uint max_iterations;  // step budget
    float scene_size;     // scene length scale (AABB diagonal) for the tolerance floor
};

struct TraceResult {
    float t;           // see the conventions above
    uint iterations;   // steps taken
    uint evaluations;  // scene SDF calls
    uint status;       // QT_STATUS_*
};

// Relative floor of the tolerance (times scene_size), for the float32 tracers.
#define QT_EPS_FLOOR_REL 1.0e-6

// Smallest positive normal float: the tolerance never drops below it, so that a zero distance always
// counts as a hit even if scene_size is 0.
#define QT_FLT_MIN 1.17549435e-38

// The cone tolerance eps(t) shared by the sphere, relaxed and enhanced tracers. QT_TEST_TOLERANCE_SCALE
// deliberately breaks it, for the test that checks that the accuracy measure notices.
float qt_tolerance(TraceParams params, float t) {
#ifdef QT_TEST_TOLERANCE_SCALE
    t *= QT_TEST_TOLERANCE_SCALE;
#endif
    return max(max(t * params.pixel_radius, QT_EPS_FLOOR_REL * params.scene_size), QT_FLT_MIN);
}

// One counted evaluation of the scene SDF at ray parameter t.
float qt_sample(Ray ray, float t, inout uint evaluations) {
    evaluations += 1u;
    return sdf(ray.o + t * ray.d);
}

TraceResult qt_result(float t, uint iterations, uint evaluations, uint status) {
    TraceResult result;
    result.t = t;
    result.iterations = iterations;
    result.evaluations = evaluations;
    result.status = status;
    return result;
}

#endif
