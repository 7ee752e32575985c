// sd_sphere: the sphere of radius r centred at the origin. EXACT.
// Written with real/rvec3/R() (see scene_api.glsl): included once per precision.
real sd_sphere(rvec3 p, real r) {
    return length(p) - r;
}
