// op_smin, op_smax: the polynomial (quadratic) smooth minimum and maximum with blend radius k > 0.
// BOUND: equal to min/max where |a - b| >= k, and at most k/4 below min (above max) elsewhere
// (exactly k/4 at a = b). 1-Lipschitz: both partial derivatives lie in [0, 1] and sum to 1, so
// the result of two 1-Lipschitz distances is one too. smooth_difference(a, b) = op_smax(a, -b, k).
// Written with real/R() (see scene_api.glsl): included once per precision.
real op_smin(real a, real b, real k) {
    real h = max(k - abs(a - b), R(0.0lf)) / k;
    return min(a, b) - h * h * k * R(0.25lf);
}

real op_smax(real a, real b, real k) {
    real h = max(k - abs(a - b), R(0.0lf)) / k;
    return max(a, b) + h * h * k * R(0.25lf);
}
