// Quadric math of quadric tracing (Balint & Kiglics, "Quadric Tracing", Acta Cybernetica 2021,
// Secs. 3-5), float32, no dependencies besides the GLSL built-ins. docs/quadric-math.md derives
// every formula and lists the measured accuracy (tests/quadric/quadric_math_test.cpp).
//
// The conic family (paper eq. 2): g(rho, z) = A rho^2 + B z^2 + C z with A = k^2, B = 2(|k| - 1/2),
// C = -k, k in [-1, 1]. A quadric is pivoted at the origin of its local frame with the unit axis n
// (pointing towards the surface): z = dot(q, n) is the axial and rho = |q - z n| the radial coordinate.
// Length unit: the conic's own (the k = +-1 circles have diameter 1); callers pre-scale q.
//
// Sides. S (the surface side, which holds all of the surface) is CLOSED and E (the empty side) is its
// OPEN complement, so that the quadric surface g = 0 itself belongs to S, and a surface point found
// on it keeps the quadric valid:
//   k > 0:  S = {g <= 0 and z >= 0}        E = {g > 0 or z < 0}
//   k < 0:  S = {g >= 0 or z >= 0}         E = {g < 0 and z < 0}
//   k = 0:  S = {z >= 0}                   E = {z < 0}           (g = -z^2: the sign of g says nothing)
// The pivot (q = 0) is in S for every k. E grows monotonically with k: the open k = -1 ball behind the
// pivot, then paraboloid (k = -1/2) and hyperboloid interiors behind it, the half-space z < 0 (k = 0),
// and finally everything but the closed k = +1 ball ahead of it.
// For 0 < |k| < 1/2 the conic is a hyperbola whose second sheet (z k < 0 side, vertex at z = -k/(1-2|k|))
// is not part of the boundary between S and E (k > 0: it lies inside E; k < 0: inside S).
#ifndef QT_QUADRIC_QUADRIC_GLSL
#define QT_QUADRIC_QUADRIC_GLSL

// +infinity: quadric_step's "the ray never leaves the empty side".
#define QT_QUADRIC_INF uintBitsToFloat(0x7f800000u)

// Paper eq. (2): (A, B, C). B = 2(|k| - 1/2) is exact in float32 for |k| in [1/4, 1] (Sterbenz) and
// exactly 0 at k = +-1/2.
vec3 quadric_coefficients(float k) {
    return vec3(k * k, 2.0 * (abs(k) - 0.5), -k);
}

// q in E (the open empty side) for the quadric (k, n) pivoted at the origin; n must be unit.
// Points on the quadric surface (g = 0, on the sheet that bounds S) and the pivot are NOT in E.
// g(q) is evaluated as A rho^2 + z (B z + C) with rho^2 = |q - z n|^2 (no |q|^2 - z^2 cancellation).
bool quadric_in_empty_side(float k, vec3 n, vec3 q) {
    vec3 abc = quadric_coefficients(k);
    float z0 = dot(q, n);
    vec3 qp = q - z0 * n;
    float g = abc.x * dot(qp, qp) + z0 * (abc.y * z0 + abc.z);
    return k < 0.0 ? (z0 < 0.0 && g < 0.0) : (z0 < 0.0 || g > 0.0);
}

// The step, unsanitised (may be -0.0; the public function maps every non-positive result to +0.0).
//
// Rule (docs/quadric-math.md section 4, checked by brute-force sampling; paper eq. (4) as printed returns
// negative steps and overshoots when q is already in S): if q is not in E, 0. Otherwise the ray leaves
// the open set E exactly where it first meets the closed set S, which is the smallest root t > 0 of
// g(q + t v) = a t^2 + b t + c that lies on the sheet bounding S; no such root: +inf.
// Instead of testing z at each root (which is ill-conditioned when the two hyperbola sheets are close,
// |k| -> 0), the roots are classified by the shape of {t : g <= 0} along the ray:
//   a > 0: one chord [t1, t2] inside one sheet; for 0 < k < 1/2 its sheet is decided by the height of
//          its midpoint, z(-b/2a) versus the centre of the hyperbola z_c = k / 2B (the sheets lie at
//          z >= 0 and z <= 2 z_c), erring towards "the S sheet" (a shorter, still safe step);
//   a < 0: two half-lines (-inf, t1] and [t2, +inf), one in each sheet (only 0 <= |k| < 1/2): the one
//          that goes to z = +inf (the k > 0 sheet of S) is [t2, +inf) if vz > 0 and (-inf, t1] if vz < 0;
//   a = 0: g is linear (ray along the axis at k = +-1/2, or along an asymptote), one half-line.
// For k < 0, q in E lies in the open region {g < 0} behind the pivot, and the first root t > 0 is where
// the ray leaves it; the signs of the two roots follow from those of a, b, c exactly (t1 t2 = c/a).
float quadric_step_raw(float k, vec3 n, vec3 q, vec3 v) {
    vec3 abc = quadric_coefficients(k);
    float A = abc.x, B = abc.y, C = abc.z;
    // Rotation-free coefficients (docs/quadric-math.md section 3), with the perpendicular parts formed explicitly:
    // rho^2 = |q_perp|^2, P = q.v - z0 vz = q_perp . v_perp, V = 1 - vz^2 = |v_perp|^2 (accurate when
    // v is nearly parallel to n, where 1 - vz^2 cancels).
    float z0 = dot(q, n);
    vec3 qp = q - z0 * n;
    float c = A * dot(qp, qp) + z0 * (B * z0 + C);
    bool in_e = k < 0.0 ? (z0 < 0.0 && c < 0.0) : (z0 < 0.0 || c > 0.0);
    if (!in_e) return 0.0;

    float inf = QT_QUADRIC_INF;
    float vz = dot(v, n);
    vec3 vp = v - vz * n;
    float a = A * dot(vp, vp) + B * vz * vz;
    float b = 2.0 * A * dot(qp, vp) + vz * (2.0 * B * z0 + C);

    if (a == 0.0) {  // linear: g = b t + c, root t0
        if (b == 0.0) return inf;  // g constant along the ray: it never crosses the quadric
        float t0 = -c / b;
        if (k < 0.0) return b > 0.0 ? t0 : inf;  // c < 0: leaves {g < 0} iff g increases
        bool forward = b < 0.0;                  // {g <= 0} = [t0, inf) if b < 0, (-inf, t0] if b > 0
        bool s_sheet = k >= 0.5 || (forward ? vz > 0.0 : vz < 0.0);
        if (!s_sheet) return inf;
        return forward ? t0 : (t0 < 0.0 ? inf : 0.0);
    }

    // Discriminant b^2 - 4ac = k^2 D without cancellation as k -> 0 (docs/quadric-math.md section 5):
    //   D = vz^2 + 4(1 - 2|k|)|M|^2 + 4k (v_perp . M) - 4k^2 L^2,
    //   M = z0 v_perp - vz q_perp = z0 v - vz q,   L = (q x v) . n.
    // (With P and V of docs/quadric-math.md section 3, 4k(P vz - V z0) equals -4k (v_perp . M).)
    vec3 m = z0 * vp - vz * qp;
    float l = dot(cross(qp, vp), n);
    float d = vz * vz - 4.0 * B * dot(m, m) + 4.0 * k * dot(vp, m) - 4.0 * A * l * l;
    // A rounded D < 0 is taken as a double root where real roots exist in exact arithmetic: k < 0 with
    // a > 0 (a c < 0), and k >= 0 with a < 0 (the ray goes from one sheet to the other). The other
    // cases test D < 0 below.
    float s = abs(k) * sqrt(max(d, 0.0));
    // Stable quadratic (Numerical Recipes 5.6): h = -(b + sgn(b) s)/2, roots h/a and c/h; never
    // c/(a t1). h = 0 only if b = 0 and s = 0: the double root -b/2a = 0.
    float h = -0.5 * (b + (b >= 0.0 ? s : -s));
    float r1 = h / a;
    float r2 = h != 0.0 ? c / h : r1;
    float t1 = min(r1, r2), t2 = max(r1, r2);

    if (k < 0.0) {
        // c < 0. a > 0: t1 <= 0 <= t2, leave at t2. a < 0: no real root (D < 0), or both roots have
        // the sign of b (b = 0: no real root); both positive: leave at t1, both negative: never.
        if (a > 0.0) return t2;
        if (d < 0.0 || b <= 0.0) return inf;
        return t1;
    }
    if (a < 0.0) {
        if (vz > 0.0) return t2 > 0.0 ? t2 : 0.0;
        return t1 < 0.0 ? inf : 0.0;  // the S half-line is behind q (t1 >= 0 would mean q in S)
    }
    // a > 0: the chord [t1, t2], if there are real roots.
    if (d < 0.0) return inf;
    if (k < 0.5) {
        float tm = -b / (2.0 * a);
        float vt = vz * tm;
        float zm = z0 + vt;
        float zc = 0.5 * k / B;
        // Tolerance for the rounding of zm (a few ulps of its terms, with margin); NaN counts as S.
        float tol = 3.814697265625e-6 * (abs(z0) + abs(vt));  // 2^-18
        if (zm - zc < -tol) return inf;  // chord in the second sheet (inside E); no other chord
    }
    if (t2 < 0.0) return inf;
    return t1;
}

// Distance along the unit direction v from q (relative to the pivot, in conic units) that is
// guaranteed to stay in E: the segment [0, t) lies in E. 0 if q is not in E (q on the surface or at the
// pivot included); +inf (QT_QUADRIC_INF, bits 0x7f800000) if the ray never leaves E. Never negative,
// never -0.0, never NaN for finite inputs with unit n and v.
float quadric_step(float k, vec3 n, vec3 q, vec3 v) {
    float t = quadric_step_raw(k, n, q, v);
    return t > 0.0 ? t : 0.0;
}

// The k solve of paper Sec. 5 for one surface point (qx, qy) = (radial, axial) relative to the pivot
// (qx >= 0; only qx^2 is used): the largest k in [-1, 1] with the point in S(k), so that every k' <= k
// keeps it out of E(k'). Solving g = 0 for k with |k| = k sgn(qy) gives (paper)
//     qx^2 k^2 + qy (2|qy| - 1) k - qy^2 = 0,
// whose roots have opposite signs (product -qy^2/qx^2). Root rule: the root with the sign of qy,
//     k* = qy (R - w) / (2 qx^2) = 2 qy / (R + w),   w = 2|qy| - 1,  R = sqrt(w^2 + 4 qx^2),
// i.e. the larger root for qy > 0 and the smaller for qy < 0 (the authors' code). Only this root
// solves the original equation with |k|: the paper's "smaller solution" is negative for qy > 0,
// which is safe (a point ahead of the pivot is never in E(k <= 0)) but not the largest k; the tests
// measure how much it gives away. Both forms are free of cancellation (the first is used for w <= 0,
// the second for w > 0), so k* carries a few ulps of relative error; it is rounded towards -1 by the
// relative margin 2^-18 (3.8e-6) so that the point is never found in E(k) in float32 either.
// Cases:
//   qy > 0:  min(k*, 1); 1 when the point is in the closed k = 1 ball (qx^2 + qy^2 - qy <= 0).
//   qy = 0:  0 (the point is on the plane z = 0: in S(0), in E(k > 0)); 1 at the pivot itself.
//   qy < 0:  k* if the point is outside the open k = -1 ball behind the pivot (qx^2 + qy^2 + qy >= 0).
//            Inside that ball no k in [-1, 1] keeps the point out of E: the result is then -1 as
//            well (an unsafe quadric); callers detect it with quadric_in_empty_side(k, n, q) at the
//            returned k (= -1), which is true there (up to float32 rounding at the ball's surface).
//   qx = 0:  linear: k* = qy / (2|qy| - 1) for |qy| > 1/2, clamped to [-1, 1]; +-1 for |qy| <= 1/2.
// Finite inputs with |qx|, |qy| below about 1e18 (4 qx^2 must not overflow).
float quadric_k_for_point(float qx, float qy) {
    if (qy == 0.0) return qx == 0.0 ? 1.0 : 0.0;
    float w = 2.0 * abs(qy) - 1.0;  // exact near |qy| = 1/2 (Sterbenz)
    float x2 = qx * qx;
    float r = sqrt(w * w + 4.0 * x2);
    float k;
    if (w > 0.0) {
        k = 2.0 * qy / (r + w);
    } else if (x2 > 0.0) {
        k = qy * (r - w) / (2.0 * x2);  // may overflow to +-inf: clamped below
    } else {
        k = qy > 0.0 ? 1.0 : -1.0;  // on the axis within 1/2 of the pivot: inside a k = +-1 ball
    }
    // Round towards -1 (multiplication keeps +-inf and the sign); 1 -+ 2^-18 are exact in float32.
    k *= k > 0.0 ? 0.999996185302734375 : 1.000003814697265625;
    return clamp(k, -1.0, 1.0);
}

// The k solve along a ray from the pivot (docs/quadric-math.md, section 6, "Along a ray"). For the
// points t v (t > 0) of a ray from the pivot with unit direction v and c = dot(v, n), the largest k
// that keeps t v out of E, k*(t v), depends on t as follows:
//   c > 0 (ahead):   it decreases with t, and stays above c / (1 + c), its limit as t -> inf;
//   c < 0 (behind):  it never decreases with t (E(k) is convex for k <= 0, with the pivot on its
//                    boundary), towards its limit -|c| / (1 + |c|);
//   c = 0:           0 for every t.
// The field's builder uses both to skip rays that cannot lower a grid point's k.

// A lower bound of quadric_k_for_point at every point t v (t > 0) of a ray with dot(v, n) = c > 0:
// c / (1 + c), lowered by 2^-14 of itself and 2^-20 to cover the float32 rounding of the solve
// (whose own margin is 2^-18) and of c.
float quadric_k_floor_ahead(float c) {
    return c / (1.0 + c) * 0.99993896484375 - 9.5367431640625e-07;
}

// For a ray with dot(v, n) = c < 0 and a bound -1 <= k_bound < 0: a distance (in the conic's unit) beyond
// which every point t v has quadric_k_for_point(t v) >= k_bound; +inf where the ray has none
// (k_bound at or above the limit -|c| / (1 + |c|), or c >= 0). It solves k*(t v) = k' for t, with k'
// raised above k_bound by 2^-14 of |k_bound| and 2^-20 for the float32 rounding: from
// g = 0 at (rho, z) = (t s, t c), s^2 = 1 - c^2,   t = c k' / ((1 - c^2) k'^2 - 2 c^2 k' - c^2).
// Beyond it the points are outside the k = -1 ball too (k* > -1 there), so a hit there is valid.
float quadric_k_reach_behind(float c, float k_bound) {
    float k = k_bound + abs(k_bound) * 6.103515625e-05 + 9.5367431640625e-07;
    float c2 = c * c;
    float den = (1.0 - c2) * k * k - 2.0 * c2 * k - c2;
    return (c < 0.0 && k > -1.0 && k < 0.0 && den > 0.0) ? c * k / den : QT_QUADRIC_INF;
}

#endif
