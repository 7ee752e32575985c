// sd_cylinder: the capped cylinder of radius r and half height hh around an axis through the
// origin, given the point's coordinates across the axis (radial, 2D) and along it (axial). EXACT.
// In the half-plane (|radial|, axial) the section is the rectangle [0, r] x [-hh, hh]: the box
// formula in 2D. It equals sd_box_excess (box.glsl) of (|radial| - r, |axial| - hh, -inf): the third
// component adds 0 to the length and never wins the max. The pruning interpreter uses that to
// evaluate boxes and cylinders with one formula (prune/tape.glsl).
// Written with real/rvec2/R() (see scene_api.glsl): included once per precision.
real sd_cylinder(rvec2 radial, real axial, real r, real hh) {
    rvec2 d = rvec2(length(radial) - r, abs(axial) - hh);
    return min(max(d.x, d.y), R(0.0lf)) + length(max(d, R(0.0lf)));
}
