// CPU-only tests of the closed-form ray intersector and camera helper (tests/support/analytic.hpp).
#include <cmath>
#include <random>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "support/analytic.hpp"

namespace qtrace::test {
namespace {

using Prim = AnalyticPrimitive;
using glm::dvec3;

constexpr double kTol = 1e-12;

void expect_vec_near(dvec3 a, dvec3 b, double tol) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

AnalyticHit one(const Prim& p, dvec3 o, dvec3 d) { return intersect({p}, o, glm::normalize(d)); }

// ---- spheres

TEST(AnalyticSphere, HeadOnHitAndNormal) {
    AnalyticHit h = one(Prim::sphere({0, 0, -5}, 1), {0, 0, 0}, {0, 0, -1});
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(h.t, 4.0, kTol);
    expect_vec_near(h.normal, {0, 0, 1}, kTol);
}

TEST(AnalyticSphere, OffsetHitMatchesChordFormula) {
    // Ray along -z at lateral offset 0.6 from the centre: t = 5 - sqrt(1 - 0.36) = 4.2.
    AnalyticHit h = one(Prim::sphere({0, 0, -5}, 1), {0.6, 0, 0}, {0, 0, -1});
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(h.t, 4.2, kTol);
    expect_vec_near(h.normal, {0.6, 0, 0.8}, kTol);
}

TEST(AnalyticSphere, MissBesideAndBehind) {
    EXPECT_FALSE(one(Prim::sphere({0, 0, -5}, 1), {1.0001, 0, 0}, {0, 0, -1}).hit);
    EXPECT_FALSE(one(Prim::sphere({0, 0, 5}, 1), {0, 0, 0}, {0, 0, -1}).hit);
}

TEST(AnalyticSphere, FromInsideExits) {
    AnalyticHit h = one(Prim::sphere({1, 2, 3}, 2), {1, 2, 3}, {0, 1, 0});
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(h.t, 2.0, kTol);
    expect_vec_near(h.normal, {0, 1, 0}, kTol);  // outward, along the ray
}

TEST(AnalyticSphere, GrazingTangentCountsAsHit) {
    // Tangent at (1, 0, -5): closed set, one touching point.
    AnalyticHit h = one(Prim::sphere({0, 0, -5}, 1), {1, 0, 0}, {0, 0, -1});
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(h.t, 5.0, 1e-9);
    expect_vec_near(h.normal, {1, 0, 0}, 1e-9);
    // Nearly tangent, inside: the chord is 2 sqrt(1 - (1 - 1e-8)^2) ~ 2.8e-4, still resolved.
    AnalyticHit in = one(Prim::sphere({0, 0, -5}, 1), {1 - 1e-8, 0, 0}, {0, 0, -1});
    ASSERT_TRUE(in.hit);
    EXPECT_NEAR(in.t, 5.0 - std::sqrt(1 - (1 - 1e-8) * (1 - 1e-8)), 1e-12);
}

TEST(AnalyticSphere, FarOriginKeepsPrecision) {
    // The half-chord form keeps the hit accurate when the origin is far away (Haines et al. 2019).
    AnalyticHit h = one(Prim::sphere({0, 0, -1e6}, 1e-3), {0, 0, 0}, {0, 0, -1});
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(h.t, 1e6 - 1e-3, 1e-9);
}

// ---- boxes

TEST(AnalyticBox, EveryFaceHeadOn) {
    Prim box = Prim::box({1, 2, 3}, {2, 4, 6});  // half sizes 1, 2, 3
    for (int axis = 0; axis < 3; ++axis) {
        for (double s : {-1.0, 1.0}) {
            dvec3 o(1, 2, 3);
            o[axis] += s * 10.0;
            dvec3 d(0.0);
            d[axis] = -s;
            AnalyticHit h = one(box, o, d);
            ASSERT_TRUE(h.hit) << axis << " " << s;
            EXPECT_NEAR(h.t, 10.0 - 0.5 * box.size[axis], kTol);
            dvec3 n(0.0);
            n[axis] = s;
            expect_vec_near(h.normal, n, kTol);
        }
    }
}

TEST(AnalyticBox, ObliqueEntryFace) {
    // Unit box [-0.5, 0.5]^3. From (-3, 0.5, 0) along (1, -1, 0): the ray reaches x = -0.5 at
    // y = -2, below the box, and the slab intervals do not overlap: miss.
    EXPECT_FALSE(one(Prim::box({0, 0, 0}, {1, 1, 1}), {-3, 0.5, 0}, {1, -1, 0}).hit);
    // From (-1, 1, 0) along (1, -1, 0): reaches the edge region; x = -0.5 at y = 0.5 (the edge).
    AnalyticHit edge = one(Prim::box({0, 0, 0}, {1, 1, 1}), {-1, 1, 0}, {1, -1, 0});
    ASSERT_TRUE(edge.hit);
    EXPECT_NEAR(edge.t, std::sqrt(0.5), kTol);
    // From (-2, 1, 0) along (2, -1, 0): y = 0.5 at x = -1 (outside), x = -0.5 at y = 0.25: side face.
    AnalyticHit side = one(Prim::box({0, 0, 0}, {1, 1, 1}), {-2, 1, 0}, {2, -1, 0});
    ASSERT_TRUE(side.hit);
    EXPECT_NEAR(side.t, 1.5 * std::sqrt(5.0) / 2.0, kTol);
    expect_vec_near(side.normal, {-1, 0, 0}, kTol);
}

TEST(AnalyticBox, RaysParallelToFaces) {
    Prim box = Prim::box({0, 0, 0}, {1, 1, 1});
    // Just above the top face, along x: miss.
    EXPECT_FALSE(one(box, {-5, 0.5 + 1e-12, 0}, {1, 0, 0}).hit);
    // Just below it: hits the x = -0.5 face.
    AnalyticHit below = one(box, {-5, 0.5 - 1e-12, 0}, {1, 0, 0});
    ASSERT_TRUE(below.hit);
    EXPECT_NEAR(below.t, 4.5, kTol);
    expect_vec_near(below.normal, {-1, 0, 0}, kTol);
    // In the face plane: the closed box is touched from x = -0.5 on.
    AnalyticHit in_plane = one(box, {-5, 0.5, 0}, {1, 0, 0});
    ASSERT_TRUE(in_plane.hit);
    EXPECT_NEAR(in_plane.t, 4.5, kTol);
}

TEST(AnalyticBox, FromInsideExits) {
    AnalyticHit h = one(Prim::box({0, 0, 0}, {2, 2, 2}), {0.5, 0, 0}, {1, 0, 0});
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(h.t, 0.5, kTol);
    expect_vec_near(h.normal, {1, 0, 0}, kTol);
}

// ---- capped cylinders

TEST(AnalyticCylinder, SideAndCapsForEveryAxis) {
    for (int axis = 0; axis < 3; ++axis) {
        Prim cyl = Prim::cylinder({0, 0, 0}, axis, 1.0, 4.0);  // radius 1, half height 2
        int u = (axis + 1) % 3;
        // Side: from 5 units out along u, head-on.
        dvec3 o(0.0);
        o[u] = 5.0;
        dvec3 d(0.0);
        d[u] = -1.0;
        AnalyticHit side = one(cyl, o, d);
        ASSERT_TRUE(side.hit) << axis;
        EXPECT_NEAR(side.t, 4.0, kTol);
        dvec3 n(0.0);
        n[u] = 1.0;
        expect_vec_near(side.normal, n, kTol);
        // Cap: along the axis from outside, inside the radius.
        dvec3 oc(0.0);
        oc[axis] = -7.0;
        oc[u] = 0.5;
        dvec3 dc(0.0);
        dc[axis] = 1.0;
        AnalyticHit cap = one(cyl, oc, dc);
        ASSERT_TRUE(cap.hit) << axis;
        EXPECT_NEAR(cap.t, 5.0, kTol);
        dvec3 nc(0.0);
        nc[axis] = -1.0;
        expect_vec_near(cap.normal, nc, kTol);
        // Parallel to the axis outside the radius: miss.
        oc[u] = 1.0 + 1e-9;
        EXPECT_FALSE(one(cyl, oc, dc).hit) << axis;
        // Over the cap, across the axis: miss.
        dvec3 over(0.0);
        over[axis] = 2.0 + 1e-9;
        over[u] = -5.0;
        dvec3 across(0.0);
        across[u] = 1.0;
        EXPECT_FALSE(one(cyl, over, across).hit) << axis;
    }
}

TEST(AnalyticCylinder, ObliqueThroughCapRim) {
    // Cylinder along y, radius 1, height 2 (y in [-1, 1]). A ray from (0, 3, -3) towards (0, 0, 0)
    // meets the plane y = 1 at z = -1: exactly the rim. Slightly steeper: the cap.
    Prim cyl = Prim::cylinder({0, 0, 0}, 1, 1.0, 2.0);
    AnalyticHit rim = one(cyl, {0, 3, -3}, {0, -3, 3});
    ASSERT_TRUE(rim.hit);
    EXPECT_NEAR(rim.t, 2.0 * std::sqrt(2.0), 1e-9);
    AnalyticHit cap = one(cyl, {0, 3, -2}, {0, -1, 1});  // y = 1 at z = 0
    ASSERT_TRUE(cap.hit);
    EXPECT_NEAR(cap.t, 2.0 * std::sqrt(2.0), kTol);
    expect_vec_near(cap.normal, {0, 1, 0}, kTol);
    AnalyticHit wall = one(cyl, {0, 0.5, -3}, {0, 0.1, 1});  // enters the side at z = -1
    ASSERT_TRUE(wall.hit);
    EXPECT_NEAR(wall.t, 2.0 * std::sqrt(1.01), kTol);
    expect_vec_near(wall.normal, {0, 0, -1}, kTol);
}

TEST(AnalyticCylinder, FromInsideExitsAndGrazes) {
    Prim cyl = Prim::cylinder({1, 1, 1}, 2, 0.5, 1.0);  // along z
    AnalyticHit exit = one(cyl, {1, 1, 1}, {0, 0, 1});
    ASSERT_TRUE(exit.hit);
    EXPECT_NEAR(exit.t, 0.5, kTol);
    expect_vec_near(exit.normal, {0, 0, 1}, kTol);
    // Tangent to the side along y at x = 1.5.
    AnalyticHit graze = one(cyl, {1.5, -4, 1}, {0, 1, 0});
    ASSERT_TRUE(graze.hit);
    EXPECT_NEAR(graze.t, 5.0, 1e-9);
    EXPECT_FALSE(one(cyl, {1.5 + 1e-9, -4, 1}, {0, 1, 0}).hit);
}

// ---- unions

TEST(AnalyticUnion, NearestPrimitiveWins) {
    std::vector<Prim> scene = {Prim::sphere({0, 0, -10}, 1), Prim::box({0, 0, -5}, {1, 1, 1}),
                               Prim::cylinder({0, 0, -20}, 1, 3, 1)};
    AnalyticHit h = intersect(scene, {0, 0, 0}, {0, 0, -1});
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(h.t, 4.5, kTol);
    expect_vec_near(h.normal, {0, 0, 1}, kTol);
}

TEST(AnalyticUnion, InsideOverlapExitsTheMergedSolid) {
    // Two overlapping spheres along x: from the first centre, the union's exit is on the second.
    std::vector<Prim> scene = {Prim::sphere({0, 0, 0}, 1), Prim::sphere({1.5, 0, 0}, 1)};
    AnalyticHit h = intersect(scene, {0, 0, 0}, {1, 0, 0});
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(h.t, 2.5, kTol);
    expect_vec_near(h.normal, {1, 0, 0}, kTol);
    // Disjoint: inside the first, the exit of the first.
    std::vector<Prim> apart = {Prim::sphere({0, 0, 0}, 1), Prim::sphere({3, 0, 0}, 1)};
    EXPECT_NEAR(intersect(apart, {0, 0, 0}, {1, 0, 0}).t, 1.0, kTol);
}

TEST(AnalyticUnion, TouchingSpheresMerge) {
    // Spacing 1, radius 0.5 (paper model 8): from inside the first, along the line of centres.
    std::vector<Prim> scene = {Prim::sphere({0, 0, 0}, 0.5), Prim::sphere({1, 0, 0}, 0.5)};
    EXPECT_NEAR(intersect(scene, {0, 0, 0}, {1, 0, 0}).t, 1.5, kTol);
    EXPECT_FALSE(intersect({}, {0, 0, 0}, {1, 0, 0}).hit);
}

TEST(AnalyticUnion, SignedDistanceAndBounds) {
    std::vector<Prim> scene = {Prim::sphere({0, 0, 0}, 1), Prim::box({3, 0, 0}, {2, 2, 2}),
                               Prim::cylinder({0, 3, 0}, 0, 0.5, 4)};
    EXPECT_NEAR(signed_distance(scene, {0, 0, 0}), -1.0, kTol);
    EXPECT_NEAR(signed_distance(scene, {3, 0, 2}), 1.0, kTol);             // above the box face
    EXPECT_NEAR(signed_distance(scene, {5, 2, 0}), std::sqrt(2.0), kTol);  // past the box edge
    EXPECT_NEAR(signed_distance(scene, {3, 3, 0}), 1.0, kTol);             // past the cylinder cap
    EXPECT_NEAR(signed_distance(scene, {0, 3, 2}), 1.5, 1e-12);            // beside the cylinder
    AnalyticBounds b = bounds(scene);
    expect_vec_near(b.lo, {-2, -1, -1}, kTol);
    expect_vec_near(b.hi, {4, 3.5, 1}, kTol);
    EXPECT_NEAR(b.diagonal(), std::sqrt(36.0 + 20.25 + 4.0), kTol);
}

// Property test: against an independent float64 sphere tracer over the exact union SDF, on random
// rays into random scenes. Hits must agree in t, lie on the surface and carry the SDF gradient as
// normal; misses must never come closer than a small distance to the surface.
TEST(AnalyticUnion, AgreesWithSphereTracingTheExactSdf) {
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    std::uniform_real_distribution<double> pos(0.2, 1.0);
    std::vector<Prim> scene;
    for (int i = 0; i < 8; ++i) {
        dvec3 c(2 * uni(rng), 2 * uni(rng), 2 * uni(rng));
        switch (i % 3) {
            case 0: scene.push_back(Prim::sphere(c, pos(rng))); break;
            case 1: scene.push_back(Prim::box(c, {2 * pos(rng), 2 * pos(rng), 2 * pos(rng)})); break;
            default: scene.push_back(Prim::cylinder(c, (i / 3) % 3, pos(rng), 2 * pos(rng))); break;
        }
    }
    int rays = 0;
    int agree = 0;
    int hits = 0;
    for (int n = 0; n < 3000; ++n) {
        dvec3 o = glm::normalize(dvec3(uni(rng), uni(rng), uni(rng))) * 8.0;
        dvec3 target(1.5 * uni(rng), 1.5 * uni(rng), 1.5 * uni(rng));
        dvec3 d = glm::normalize(target - o);
        if (signed_distance(scene, o) <= 0.0) continue;
        ++rays;
        AnalyticHit h = intersect(scene, o, d);
        // Sphere trace the exact SDF (steps never overshoot).
        double t = 0.0;
        bool traced_hit = false;
        double closest = 1e300;
        for (int i = 0; i < 100000 && t < 30.0; ++i) {
            double r = signed_distance(scene, o + t * d);
            closest = std::min(closest, r);
            if (r < 1e-11) {
                traced_hit = true;
                break;
            }
            t += r;
        }
        if (traced_hit != h.hit) {
            // Only rays that graze the surface may disagree.
            EXPECT_LT(closest, 1e-6) << "ray " << n;
            continue;
        }
        ++agree;
        if (!h.hit) continue;
        ++hits;
        EXPECT_NEAR(h.t, t, 1e-6) << "ray " << n;
        dvec3 p = o + h.t * d;
        EXPECT_NEAR(signed_distance(scene, p), 0.0, 1e-9) << "ray " << n;
        EXPECT_NEAR(glm::length(h.normal), 1.0, 1e-12);
        EXPECT_LE(glm::dot(h.normal, d), 1e-12) << "entry normals face the ray";
        // Gradient of the SDF just outside the hit point (away from edges it equals the normal).
        const double e = 1e-7;
        dvec3 q = p + 1e-5 * h.normal;
        dvec3 g(signed_distance(scene, q + dvec3(e, 0, 0)) - signed_distance(scene, q - dvec3(e, 0, 0)),
                signed_distance(scene, q + dvec3(0, e, 0)) - signed_distance(scene, q - dvec3(0, e, 0)),
                signed_distance(scene, q + dvec3(0, 0, e)) - signed_distance(scene, q - dvec3(0, 0, e)));
        g /= 2 * e;
        if (std::abs(glm::length(g) - 1.0) < 1e-3 && std::abs(glm::dot(g, h.normal)) > 0.5) {
            EXPECT_GT(glm::dot(glm::normalize(g), h.normal), 1.0 - 1e-4) << "ray " << n;
        }
    }
    EXPECT_GT(rays, 2500);
    EXPECT_GT(hits, 1000);
    EXPECT_GE(agree, rays - 3);
}

// ---- camera

TEST(AnalyticCamera, BasisAndCentrePixel) {
    CameraBasis cam = CameraBasis::look_at({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 90.0);
    expect_vec_near(cam.forward, {0, 0, -1}, kTol);
    expect_vec_near(cam.right, {1, 0, 0}, kTol);
    expect_vec_near(cam.up, {0, 1, 0}, kTol);
    EXPECT_NEAR(cam.tan_half_fov, 1.0, kTol);
    EXPECT_NEAR(cam.pixel_radius(100), 0.01, kTol);
    // Odd image: the middle pixel looks straight ahead.
    expect_vec_near(camera_ray(cam, 2, 2, 5, 5), {0, 0, -1}, kTol);
}

TEST(AnalyticCamera, ExactFormulaTopRowAndAspect) {
    CameraBasis cam = CameraBasis::look_at({1, 2, 3}, {1, 2, 2}, {0, 1, 0}, 60.0);
    const int W = 640;
    const int H = 480;
    double th = std::tan(30.0 * std::acos(-1.0) / 180.0);
    for (auto [x, y] : {std::pair{0, 0}, std::pair{639, 479}, std::pair{100, 300}}) {
        double sx = (2.0 * (x + 0.5) / W - 1.0) * th * W / H;
        double sy = (1.0 - 2.0 * (y + 0.5) / H) * th;
        dvec3 expected = glm::normalize(dvec3(sx, sy, -1.0));
        expect_vec_near(camera_ray(cam, x, y, W, H), expected, 1e-14);
    }
    EXPECT_GT(camera_ray(cam, 320, 0, W, H).y, 0.0);   // y = 0 is the top row
    EXPECT_LT(camera_ray(cam, 0, 240, W, H).x, 0.0);   // x = 0 is the left column
    EXPECT_NEAR(glm::length(camera_ray(cam, 17, 33, W, H)), 1.0, 1e-15);
}

TEST(AnalyticCamera, NonAxisAlignedBasisIsOrthonormal) {
    CameraBasis cam = CameraBasis::look_at({4, 4.5, 4}, {0, 0, 0}, {0, 1, 0}, 61.927513064147);
    EXPECT_NEAR(glm::dot(cam.forward, cam.right), 0.0, kTol);
    EXPECT_NEAR(glm::dot(cam.forward, cam.up), 0.0, kTol);
    EXPECT_NEAR(glm::dot(cam.right, cam.up), 0.0, kTol);
    EXPECT_NEAR(glm::length(cam.up), 1.0, kTol);
    EXPECT_GT(cam.up.y, 0.0);
    EXPECT_NEAR(cam.tan_half_fov, 0.6, 1e-12);  // the quadtrace camera: image plane +-0.8 x +-0.6
}

}  // namespace
}  // namespace qtrace::test
