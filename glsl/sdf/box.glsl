// sd_box: the axis-aligned box centred at the origin with half extents b (> 0). EXACT.
// q = |p| - b is the excess over the three face pairs: outside, the distance is the length of its
// positive part; inside (all q < 0), it is the largest (closest to zero) component. sd_box_excess
// is that formula of q alone; the pruning interpreter evaluates cylinders with it too (cylinder.glsl).
// Written with real/rvec3/R() (see scene_api.glsl): included once per precision.
real sd_box_excess(rvec3 q) {
    return length(max(q, R(0.0lf))) + min(max(q.x, max(q.y, q.z)), R(0.0lf));
}

real sd_box(rvec3 p, rvec3 b) {
    return sd_box_excess(abs(p) - b);
}
