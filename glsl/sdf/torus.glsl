// sd_torus: the torus around an axis through the origin: the circle of radius ring in the plane
// across the axis, thickened by tube, given the point's coordinates across the axis (radial, 2D)
// and along it (axial). EXACT for tube <= ring (for a spindle torus, tube > ring: exact outside,
// a bound inside).
// Written with real/rvec2/R() (see scene_api.glsl): included once per precision.
real sd_torus(rvec2 radial, real axial, real ring, real tube) {
    return length(rvec2(length(radial) - ring, axial)) - tube;
}
