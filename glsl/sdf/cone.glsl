// sd_cone: the capped cone (frustum) around an axis through the origin, radius r1 at axial = -hh
// and r2 at axial = +hh (r1, r2 >= 0, not both 0; hh > 0), given the point's coordinates across
// the axis (radial, 2D) and along it (axial). EXACT.
// In the half-plane (rho, y) = (|radial|, axial) the section is the trapezoid with corners
// (0, -hh), (r1, -hh), (r2, hh), (0, hh). The surface of the solid of revolution is swept by the
// bottom edge, the top edge and the slanted side (not the edge on the axis), and the closest
// surface point of a point lies in the point's own half-plane, so the distance is the smallest
// distance to those three segments, negated inside the trapezoid.
// Written with real/rvec2/R() (see scene_api.glsl): included once per precision.
real sd_cone(rvec2 radial, real axial, real r1, real r2, real hh) {
    real rho = length(radial);
    real bottom = length(rvec2(max(rho - r1, R(0.0lf)), axial + hh));  // segment (0,-hh)-(r1,-hh)
    real top = length(rvec2(max(rho - r2, R(0.0lf)), axial - hh));     // segment (0,hh)-(r2,hh)
    rvec2 e = rvec2(r2 - r1, R(2.0lf) * hh);                           // side (r1,-hh) -> (r2,hh)
    rvec2 w = rvec2(rho - r1, axial + hh);
    real t = clamp(dot(w, e) / dot(e, e), R(0.0lf), R(1.0lf));
    real side = length(w - e * t);
    real d = min(min(bottom, top), side);
    // Inside: between the caps and on the axis side of the slanted edge (e x w > 0).
    bool inside = abs(axial) < hh && e.x * w.y - e.y * w.x > R(0.0lf);
    return inside ? -d : d;
}
