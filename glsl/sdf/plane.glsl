// sd_plane: the half-space dot(n, p) <= d, n a unit vector. EXACT.
// Written with real/rvec3/R() (see scene_api.glsl): included once per precision.
real sd_plane(rvec3 p, rvec3 n, real d) {
    return dot(p, n) - d;
}
