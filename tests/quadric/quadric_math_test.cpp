// The quadric math of glsl/quadric/quadric.glsl (float32, on the GPU through tests/quadric_eval.comp)
// against a double-precision oracle written here from the definitions only: the conic family, the
// two sides, dense sampling along rays and bisection in k. No formula of the implementation (the
// rotation-free coefficients, the discriminant, the root rules) is reused by the oracle.
//
// Every test prints its measured worst cases (docs/quadric-math.md quotes them).
// Tolerances, all relative to s = max(1, |q|, |p|) for a point p on the ray from q (conic units; float32
// rounding grows with both the ray origin and the distance travelled):
//   kSlack      1e-4  a sample before the step may lie in S if it is no deeper than kSlack s
//                     (first-order distance |g|/|grad g| to the boundary, see depth_in_s);
//   kBand       1e-4  a step shorter than 0.99 x the sampled entry into S is accepted if the point it
//                     reaches lies within kBand s of S (a chord too short for the sampling, a float32
//                     near-tangency), and counted;
//   kSideBand   1e-5  quadric_in_empty_side may disagree with the definition within kSideBand s of
//                     the boundary (float32 rounding of the inputs' dot products).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <span>
#include <vector>

#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include "engine/buffer.hpp"
#include "engine/context.hpp"
#include "gpu_fixture.hpp"
#include "engine/pipeline.hpp"
#include "engine/shader_compiler.hpp"

namespace qtrace {
namespace {

using glm::dvec3;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSlack = 1e-4;
constexpr double kBand = 1e-4;
constexpr double kSideBand = 1e-5;

// The layout of tests/quadric_eval.comp (std430).
struct Case {
  float kq[4];  // k, qx, qy, -
  float n[4];
  float q[4];
  float v[4];
};
struct Result {
  float side, step, kp, side_b;  // see quadric_eval.comp
  float a, b, c, kb;
  float floor_ahead, reach_behind, unused[2];
};
static_assert(sizeof(Case) == 64 && sizeof(Result) == 48);

Case make_case(float k, dvec3 n, dvec3 q, dvec3 v, float qx = 0, float qy = 0) {
  return {{k, qx, qy, 0},
          {float(n.x), float(n.y), float(n.z), 0},
          {float(q.x), float(q.y), float(q.z), 0},
          {float(v.x), float(v.y), float(v.z), 0}};
}
dvec3 n_of(const Case& c) { return glm::normalize(dvec3(c.n[0], c.n[1], c.n[2])); }
dvec3 q_of(const Case& c) { return dvec3(c.q[0], c.q[1], c.q[2]); }
dvec3 v_of(const Case& c) { return dvec3(c.v[0], c.v[1], c.v[2]); }

// ------------------------------------------------------------------------------------------------
// Oracle (double): the definitions of docs/quadric-math.md, sections 1 and 2.

struct Local {
  double rho2, z;  // radial^2 and axial coordinate in the frame of the unit axis n
};
Local local(dvec3 n, dvec3 p) {
  const double z = glm::dot(p, n);
  const dvec3 perp = p - z * n;
  return {glm::dot(perp, perp), z};
}
double conic_a(double k) { return k * k; }
double conic_b(double k) { return 2 * (std::abs(k) - 0.5); }
double conic_c(double k) { return -k; }
double g_of(double k, Local l) { return conic_a(k) * l.rho2 + conic_b(k) * l.z * l.z + conic_c(k) * l.z; }
// |grad g| in the (rho, z) plane.
double grad_of(double k, Local l) {
  const double gr = 2 * conic_a(k) * std::sqrt(l.rho2), gz = 2 * conic_b(k) * l.z + conic_c(k);
  return std::sqrt(gr * gr + gz * gz);
}
// E (open): k > 0: g > 0 or z < 0; k < 0: g < 0 and z < 0; k = 0: z < 0.
bool in_e(double k, Local l) {
  const double g = g_of(k, l);
  if (k > 0) return g > 0 || l.z < 0;
  if (k < 0) return g < 0 && l.z < 0;
  return l.z < 0;
}
double safe_div(double x, double y) { return y > 0 ? x / y : kInf; }
// For a point of S: an estimate of its distance to E (first order in g, and the half-spaces z >= 0
// that hold S (k > 0) and z < 0 that holds E (k < 0)).
double depth_in_s(double k, Local l) {
  const double g = g_of(k, l);
  if (k == 0) return l.z;
  if (k > 0) return std::min(safe_div(-g, grad_of(k, l)), l.z);
  if (l.z >= 0) return std::max(l.z, g > 0 ? safe_div(g, grad_of(k, l)) : 0.0);
  return safe_div(g, grad_of(k, l));
}
// For a point of E: an estimate of its distance to S, counting only the sheet that bounds S (the
// other hyperbola sheet of 0 < |k| < 1/2 is not near S).
double distance_to_s(double k, Local l) {
  const double g = g_of(k, l);
  if (k == 0) return -l.z;
  if (k < 0) return std::min(safe_div(-g, grad_of(k, l)), -l.z);
  double d = std::max(-l.z, 0.0);
  const double zc = 0.5 * k / conic_b(k);  // centre of the hyperbola (0 < k < 1/2)
  if (g > 0 && (k >= 0.5 || l.z >= zc)) d = std::max(d, safe_div(g, grad_of(k, l)));
  return d;
}
// Distance of a point to the boundary, for the side test's band.
double boundary_distance(double k, Local l) {
  const double g = g_of(k, l);
  if (k == 0) return std::abs(l.z);
  return std::min(safe_div(std::abs(g), grad_of(k, l)), std::abs(l.z));
}

// Paper eq. (4) as printed, in double (for the comparison only).
double eq4_step(double k, dvec3 n, dvec3 q, dvec3 v) {
  const double A = conic_a(k), B = conic_b(k), C = conic_c(k);
  const double z0 = glm::dot(q, n), vz = glm::dot(v, n);
  const dvec3 qp = q - z0 * n, vp = v - vz * n;
  const double a = A * glm::dot(vp, vp) + B * vz * vz;
  const double b = 2 * A * glm::dot(qp, vp) + 2 * B * z0 * vz + C * vz;
  const double c = A * glm::dot(qp, qp) + B * z0 * z0 + C * z0;
  double t1 = -kInf, t2 = kInf;
  const double disc = b * b - 4 * a * c;
  if (disc >= 0 && (a != 0 || b != 0)) {
    const double h = -0.5 * (b + std::copysign(std::sqrt(disc), b));
    const double r1 = h / a, r2 = h != 0 ? c / h : r1;
    t1 = std::min(r1, r2);
    t2 = std::max(r1, r2);
    if (k != 0 && std::abs(k) < 0.5) {
      if ((z0 + t1 * vz) * k < 0)
        t1 = -kInf;
      else if ((z0 + t2 * vz) * k < 0)
        t2 = kInf;
    }
  }
  if (t1 == -kInf) return t2;
  if (0 < t2 && t2 < kInf) return t1;
  if (t1 < 0) return kInf;
  return 0;
}

// Dense sampling of q + t v against S: uniform steps of s/2000 up to 2s, then geometric steps of
// ratio 1 + 1e-3 up to 1e5 s (s = max(1, |q|)); the first entry into S is refined by bisection.
struct RaySampling {
  bool q_in_s = false;
  double entry = kInf;      // first t >= 0 in S (kInf: none up to the cap)
  double cap = 0;
  double worst_depth = 0;   // max depth / s of the S samples with t < step
};
RaySampling sample_ray(double k, dvec3 n, dvec3 q, dvec3 v, double step) {
  RaySampling r;
  const double s = std::max(1.0, glm::length(q));
  r.cap = 1e5 * s;
  const double h = s / 2000;
  auto in_s = [&](double t) { return !in_e(k, local(n, q + t * v)); };
  double t_prev = 0;
  for (double t = 0;;) {
    const dvec3 p = q + t * v;
    const Local l = local(n, p);
    const bool s_here = !in_e(k, l);
    if (s_here && t < step) r.worst_depth = std::max(r.worst_depth, depth_in_s(k, l) / std::max(s, glm::length(p)));
    if (s_here && r.entry == kInf) {
      if (t == 0) {
        r.q_in_s = true;
        r.entry = 0;
      } else {
        double lo = t_prev, hi = t;
        for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
          const double mid = 0.5 * (lo + hi);
          (in_s(mid) ? hi : lo) = mid;
        }
        r.entry = hi;
      }
    }
    if (r.entry < kInf && t >= step) break;
    if (r.entry < kInf && r.worst_depth > kSlack) break;  // already a violation
    t_prev = t;
    t = t < 2 * s ? t + h : t * (1 + 1e-3);
    if (t > r.cap) break;
  }
  return r;
}

// Largest k in [-1, 1] with the 2D point (qx, qy) not in E(k), by bisection on the definition
// (E grows with k); -kInf when even k = -1 has it in E.
double k_by_bisection(double qx, double qy) {
  const Local l{qx * qx, qy};
  if (in_e(-1, l)) return -kInf;
  if (!in_e(1, l)) return 1;
  double lo = -1, hi = 1;
  for (int i = 0; i < 200 && hi - lo > 1e-17; ++i) {
    const double mid = 0.5 * (lo + hi);
    (in_e(mid, l) ? hi : lo) = mid;
  }
  return lo;
}

// ------------------------------------------------------------------------------------------------
// Inputs.

const std::vector<double>& special_ks() {
  static const std::vector<double> ks = [] {
    std::vector<double> v;
    for (double base : {1.0, 0.75, 0.5, 0.25, 0.0})
      for (double d : {0.0, 1e-7, -1e-7, 1e-6, -1e-6})
        for (double sign : {1.0, -1.0}) {
          const double k = sign * (base + d);
          if (std::abs(k) <= 1) v.push_back(double(float(k)));
        }
    for (double k : {1e-5, -1e-5, 1e-4, -1e-4, 1e-3, -1e-3}) v.push_back(double(float(k)));
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    return v;
  }();
  return ks;
}

class Gen {
 public:
  explicit Gen(std::uint64_t seed) : rng_(seed) {}
  double uni(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }
  dvec3 unit() {
    std::normal_distribution<double> g;
    for (;;) {
      const dvec3 u(g(rng_), g(rng_), g(rng_));
      const double len = glm::length(u);
      if (len > 1e-6) return u / len;
    }
  }
  dvec3 axis() {
    dvec3 u(0.0);
    u[pick(3)] = pick(2) ? 1.0 : -1.0;
    return u;
  }
  dvec3 perpendicular(dvec3 n) {
    for (;;) {
      const dvec3 u = unit();
      const dvec3 p = u - glm::dot(u, n) * n;
      if (glm::length(p) > 1e-3) return glm::normalize(p);
    }
  }
  dvec3 in_ball(double radius) {
    for (;;) {
      const dvec3 p(uni(-1, 1), uni(-1, 1), uni(-1, 1));
      if (glm::dot(p, p) <= 1) return radius * p;
    }
  }
  double k_value() {
    const int r = pick(100);
    const auto& ks = special_ks();
    if (r < 40) return ks[std::size_t(pick(int(ks.size())))];
    if (r < 55) return double(float(uni(-1e-4, 1e-4)));
    return double(float(uni(-1, 1)));
  }

 private:
  std::mt19937_64 rng_;
};

// A point on the quadric surface in the direction u from the pivot (0 if there is none).
dvec3 on_surface(double k, dvec3 n, dvec3 u) {
  const double uz = glm::dot(u, n), ur2 = 1 - uz * uz;
  const double den = conic_a(k) * ur2 + conic_b(k) * uz * uz;
  if (den == 0) return dvec3(0.0);
  const double r = -conic_c(k) * uz / den;
  if (!(r > 0) || r > 10 || (k != 0 && uz * k < 0)) return dvec3(0.0);
  return r * u;
}

// ------------------------------------------------------------------------------------------------

class QuadricMathTest : public test::GpuTest {
 protected:
  std::vector<Result> evaluate(const std::vector<Case>& cases) {
    const auto spirv = engine::compile_compute({"tests/quadric_eval.comp", {}, {}});
    engine::ComputePipeline pipeline(
        ctx(), spirv, {{{0, vk::DescriptorType::eStorageBuffer}, {1, vk::DescriptorType::eStorageBuffer}}, 16, {}});
    engine::Buffer in(ctx(), cases.size() * sizeof(Case), vk::BufferUsageFlagBits::eStorageBuffer,
                      engine::MemoryKind::device_local);
    engine::Buffer out(ctx(), cases.size() * sizeof(Result), vk::BufferUsageFlagBits::eStorageBuffer,
                       engine::MemoryKind::device_local);
    in.upload_values(std::span<const Case>(cases));
    pipeline.set_storage_buffer(0, in);
    pipeline.set_storage_buffer(1, out);
    const std::uint32_t count = std::uint32_t(cases.size());
    const std::uint32_t push[4] = {count, 0, 0, 0};
    ctx().submit_and_wait([&](vk::CommandBuffer cb) {
      pipeline.dispatch(cb, (count + 63) / 64, 1, 1, std::as_bytes(std::span(push)));
    });
    return out.download_as<Result>();
  }
};

// (A, B, C) of paper eq. (2) for the special k values.
TEST_F(QuadricMathTest, CoefficientsFollowEquation2) {
  std::vector<Case> cases;
  for (double k : special_ks()) cases.push_back(make_case(float(k), {0, 0, 1}, {0, 0, 0}, {0, 0, 1}));
  const auto res = evaluate(cases);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const float k = cases[i].kq[0];
    EXPECT_FLOAT_EQ(res[i].a, k * k) << "k = " << k;
    EXPECT_FLOAT_EQ(res[i].b, 2.0f * (std::abs(k) - 0.5f)) << "k = " << k;
    EXPECT_FLOAT_EQ(res[i].c, -k) << "k = " << k;
  }
  std::printf("  coefficients: %zu k values checked\n", cases.size());
}

// The shapes of the k regimes (k = +-1 circles of diameter 1, +-1/2 parabolas, 0 the plane, and an
// ellipse and a hyperbola on each side), as membership of E and as exact steps. n = +z throughout,
// so (x, 0, z) has rho = |x| exactly.
TEST_F(QuadricMathTest, TableOfShapes) {
  struct SideRow {
    float k, rho, z;
    bool in_e;
  };
  const SideRow sides[] = {
      // k = 1: the closed ball of diameter 1 ahead (centre (0, 1/2)) is S.
      {1, 0, 0.5f, false}, {1, 0, 1, false}, {1, 0.5f, 0.5f, false}, {1, 0, 1.001f, true},
      {1, 0.501f, 0.5f, true}, {1, 0, -0.001f, true}, {1, 0, 0, false}, {1, 0.001f, 0, true},
      // k = -1: the open ball of diameter 1 behind is E.
      {-1, 0, -0.5f, true}, {-1, 0, -1, false}, {-1, 0.5f, -0.5f, false}, {-1, 0, -0.999f, true},
      {-1, 0.499f, -0.5f, true}, {-1, 0, -1.001f, false}, {-1, 0, 0.001f, false}, {-1, 0, 0, false},
      // k = 1/2: S is the closed paraboloid z >= rho^2 / 2.
      {0.5f, 2, 2, false}, {0.5f, 2, 2.01f, false}, {0.5f, 2, 1.99f, true}, {0.5f, 0, 1000, false},
      {0.5f, 1000, 1, true}, {0.5f, 0, -0.001f, true},
      // k = -1/2: E is the open paraboloid z < -rho^2 / 2.
      {-0.5f, 2, -2, false}, {-0.5f, 2, -2.01f, true}, {-0.5f, 2, -1.99f, false}, {-0.5f, 0, -1000, true},
      {-0.5f, 0, 0.001f, false},
      // k = 0: E is the half-space z < 0.
      {0, 5, 0, false}, {0, 5, -0.001f, true}, {0, 5, 0.001f, false}, {0, 1000, -1e-6f, true}, {0, 0, 0, false},
      // k = 3/4: the closed ellipsoid ahead, from z = 0 to z = 3/2 on the axis, is S.
      {0.75f, 0, 1.5f, false}, {0.75f, 0, 1.51f, true}, {0.75f, 0.7f, 0.75f, false}, {0.75f, 0.72f, 0.75f, true},
      // k = -3/4: the open ellipsoid behind is E.
      {-0.75f, 0, -1.5f, false}, {-0.75f, 0, -1.49f, true}, {-0.75f, 0.72f, -0.75f, false},
      // k = 1/4: hyperbola rho^2/16 - z^2/2 - z/4 = 0; S is inside the sheet through the pivot; the
      // second sheet (vertex z = -1/2) lies in E.
      {0.25f, 2, 0.5f, false}, {0.25f, 1.9f, 0.5f, false}, {0.25f, 2.1f, 0.5f, true}, {0.25f, 0, -1, true},
      {0.25f, 0, -0.25f, true}, {0.25f, 0, 5, false},
      // k = -1/4: mirrored; the second sheet (vertex z = +1/2) lies in S.
      {-0.25f, 2, -0.5f, false}, {-0.25f, 1.9f, -0.5f, true}, {-0.25f, 2.1f, -0.5f, false},
      {-0.25f, 0, 1, false}, {-0.25f, 0, 0.25f, false}, {-0.25f, 0, -5, true},
  };
  struct StepRow {
    float k;
    dvec3 q, v;
    double t;
  };
  const double inf = kInf;
  const StepRow steps[] = {
      {1, {0, 0, 2}, {0, 0, -1}, 1},           // down onto the top of the ball
      {1, {0, 0, -3}, {0, 0, 1}, 3},           // up to the pivot
      {1, {0, 0, 2}, {0, 0, 1}, inf},          // away
      {1, {-2, 0, 0.5}, {1, 0, 0}, 1.5},       // sideways into the ball
      {1, {0, 0, 0.5}, {1, 0, 0}, 0},          // already in S
      {-1, {0, 0, -0.5}, {1, 0, 0}, 0.5},      // out of the ball behind, sideways
      {-1, {0, 0, -0.5}, {0, 0, -1}, 0.5},     // ... downwards
      {-1, {0, 0, -0.5}, {0, 0, 1}, 0.5},      // ... to the pivot
      {-1, {0, 0, 0.5}, {0, 0, -1}, 0},        // not in E
      {0.5f, {0, 0, -1}, {0, 0, 1}, 1},        // along the axis: a = 0 (linear)
      {0.5f, {2, 0, 0}, {0, 0, 1}, 2},         // up into the paraboloid at z = rho^2/2
      {0.5f, {2, 0, 0}, {0, 0, -1}, inf},
      {0.5f, {2, 0, 0}, {1, 0, 0}, inf},
      {-0.5f, {0, 0, -2}, {1, 0, 0}, 2},       // out of the paraboloid behind
      {-0.5f, {0, 0, -2}, {0, 0, 1}, 2},       // along the axis (linear) to the pivot
      {0, {0, 0, -1}, {0, 0.6, 0.8}, 1.25},    // the plane
      {0, {0, 0, -1}, {0, 0, 1}, 1},
      {0, {0, 0, -1}, {1, 0, 0}, inf},         // parallel to the plane: a = b = 0
      {0, {0, 0, -1}, {0, 0, -1}, inf},
      {0.75f, {0, 0, 3}, {0, 0, -1}, 1.5},     // onto the top of the ellipsoid
      {0.25f, {0, 0, -1}, {0, 0, 1}, 1},       // through the second sheet (stays in E) to the pivot
      {0.25f, {0, 0, -1}, {0, 0, -1}, inf},
      {0.25f, {0, 0, -0.25}, {0, 0, 1}, 0.25}, // from the centre of the hyperbola
      {-0.25f, {0, 0, -1}, {0, 0, 1}, 1},      // k < 0: leaves E at the pivot
      {-0.25f, {0, 0, -1}, {1, 0, 0}, std::sqrt(12.0)},
  };
  std::vector<Case> cases;
  for (const auto& r : sides) cases.push_back(make_case(r.k, {0, 0, 1}, {r.rho, 0, r.z}, {1, 0, 0}));
  for (const auto& r : steps) cases.push_back(make_case(r.k, {0, 0, 1}, r.q, r.v));
  const auto res = evaluate(cases);
  std::size_t i = 0;
  for (const auto& r : sides) {
    EXPECT_EQ(res[i].side != 0, r.in_e) << "k = " << r.k << ", (rho, z) = (" << r.rho << ", " << r.z << ")";
    EXPECT_EQ(in_e(r.k, local({0, 0, 1}, {r.rho, 0, r.z})), r.in_e) << "oracle, k = " << r.k << " (" << r.rho
                                                                    << ", " << r.z << ")";
    ++i;
  }
  double worst = 0;
  for (const auto& r : steps) {
    const double t = res[i].step;
    if (std::isinf(r.t) || r.t == 0) {
      EXPECT_EQ(t, r.t) << "k = " << r.k << ", q = (" << r.q.x << ", " << r.q.y << ", " << r.q.z << "), v = ("
                        << r.v.x << ", " << r.v.y << ", " << r.v.z << ")";
    } else {
      EXPECT_NEAR(t, r.t, 1e-6 * r.t) << "k = " << r.k << ", q = (" << r.q.x << ", " << r.q.y << ", " << r.q.z
                                      << "), v = (" << r.v.x << ", " << r.v.y << ", " << r.v.z << ")";
      worst = std::max(worst, std::abs(t - r.t) / r.t);
    }
    ++i;
  }
  std::printf("  shapes: %zu side rows, %zu step rows; worst relative step error %.3g\n", std::size(sides),
              std::size(steps), worst);
}

// quadric_in_empty_side against the definition, on random points, for the special k values and
// random k. Also checks, in double, that E grows with k (the property the k solve relies on).
TEST_F(QuadricMathTest, EmptySideMatchesTheDefinition) {
  Gen gen(11);
  std::vector<Case> cases;
  std::vector<double> ks = special_ks();
  for (int i = 0; i < 20; ++i) ks.push_back(double(float(gen.uni(-1, 1))));
  for (double k : ks) {
    for (int i = 0; i < 1200; ++i) {
      const dvec3 n = i % 5 == 0 ? gen.axis() : gen.unit();
      dvec3 q;
      const int r = i % 10;
      if (r < 6)
        q = gen.in_ball(3);
      else if (r < 8)
        q = gen.in_ball(std::pow(10.0, gen.uni(-6, -1)));
      else {
        q = on_surface(k, n, gen.unit());
        q *= 1 + gen.uni(-1e-3, 1e-3);
      }
      cases.push_back(make_case(float(k), n, q, n));
    }
  }
  // The pivot itself, for every k.
  for (double k : ks) cases.push_back(make_case(float(k), gen.unit(), {0, 0, 0}, {0, 0, 1}));
  const auto res = evaluate(cases);
  int mismatches = 0, in_band = 0, pivot_bad = 0, in_e_count = 0;
  double worst_band = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const double k = cases[i].kq[0];
    const dvec3 q = q_of(cases[i]);
    const Local l = local(n_of(cases[i]), q);
    const bool want = in_e(k, l), got = res[i].side != 0;
    in_e_count += want;
    if (glm::length(q) == 0) {
      pivot_bad += got;
      continue;
    }
    if (want == got) continue;
    const double bd = boundary_distance(k, l) / std::max(1.0, glm::length(q));
    if (bd <= kSideBand) {
      ++in_band;
      worst_band = std::max(worst_band, bd);
    } else {
      ++mismatches;
      if (mismatches <= 5)
        ADD_FAILURE() << "k = " << k << ", q = (" << q.x << ", " << q.y << ", " << q.z << "): GPU says "
                      << (got ? "E" : "S") << ", boundary distance " << bd;
    }
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(pivot_bad, 0) << "the pivot must never be in E";

  // E grows with k: over a fine k grid, once a point is in E it stays in E.
  int monotone_bad = 0;
  for (int i = 0; i < 20000; ++i) {
    const dvec3 n = gen.unit(), q = i % 2 ? gen.in_ball(3) : gen.in_ball(1e-2);
    const Local l = local(n, q);
    bool was = false;
    for (int j = -1000; j <= 1000; ++j) {
      const bool e = in_e(j / 1000.0, l);
      monotone_bad += was && !e;
      was = was || e;
    }
  }
  EXPECT_EQ(monotone_bad, 0);
  std::printf("  side: %zu points (%d in E) over %zu k values; %d mismatches outside the band, %d inside it "
              "(worst boundary distance %.3g of max(1,|q|)); pivot never in E: %s; E monotone in k (oracle, 20000 "
              "points x 2001 k): %d violations\n",
              cases.size(), in_e_count, ks.size(), mismatches, in_band, worst_band, pivot_bad ? "no" : "yes",
              monotone_bad);
}

// quadric_step: conservative (a), not wasteful (b), finite and non-negative (c), on >= 20 000 random
// rays with special directions, plus paper eq. (4) as printed on the same rays for comparison.
TEST_F(QuadricMathTest, StepIsConservativeAndTight) {
  Gen gen(2024);
  std::vector<Case> cases;
  const int kRays = 24000;
  const char* kinds[] = {"random", "+-n", "perpendicular", "asymptote", "near asymptote", "to/from pivot",
                         "axis-aligned"};
  std::vector<int> kind_of;
  for (int i = 0; i < kRays; ++i) {
    const double k = gen.k_value();
    const bool aligned = gen.pick(5) == 0;
    const dvec3 n = aligned ? gen.axis() : gen.unit();
    dvec3 q;
    const int rq = gen.pick(100);
    if (rq < 50)
      q = gen.in_ball(3);
    else if (rq < 65)
      q = gen.unit() * std::pow(10.0, gen.uni(-5, -1));
    else if (rq < 90) {
      q = on_surface(k, n, gen.unit()) * (1 + gen.uni(-1e-3, 1e-3));
      if (glm::length(q) == 0) q = gen.in_ball(3);
    } else if (rq < 95)
      q = gen.in_ball(10);
    else
      q = gen.in_ball(1000);  // scale-free units (q / d) next to the surface reach far
    int kind = 0;
    dvec3 v = gen.unit();
    const int rv = gen.pick(100);
    const double ak = std::abs(k);
    if (rv < 45) {
      kind = 0;
    } else if (rv < 55) {
      kind = 1;
      v = gen.pick(2) ? n : -n;
    } else if (rv < 65) {
      kind = 2;
      v = gen.perpendicular(n);
    } else if (rv < 80 && ak > 0 && ak < 0.5) {
      // Asymptote directions of the hyperbola: |vz| = |k| / (1 - |k|) (a = 0 in t^2).
      kind = rv < 73 ? 3 : 4;
      double vz = ak / (1 - ak) * (gen.pick(2) ? 1 : -1);
      if (kind == 4) vz *= 1 + gen.uni(-1e-5, 1e-5);
      v = vz * n + std::sqrt(1 - vz * vz) * gen.perpendicular(n);
    } else if (rv < 88 && glm::length(q) > 0) {
      kind = 5;
      v = glm::normalize(q) * (gen.pick(2) ? -1.0 : 1.0);
    } else if (rv < 96 && aligned) {
      kind = 6;
      v = gen.axis();
    }
    cases.push_back(make_case(float(k), n, q, v));
    kind_of.push_back(kind);
  }
  const auto res = evaluate(cases);

  int bad_value = 0, bad_inf_bits = 0, violations = 0, wasteful = 0, band = 0, from_s = 0, in_e_rays = 0;
  int planar = 0, infinite = 0, exact = 0, finite_entries = 0, zero_in_e = 0, side_step_bad = 0;
  double near_low = kInf, near_high = 0, near_abs = 0;  // step/entry and |step - entry|/s for entries <= 10 s
  int kind_count[7] = {}, kind_fail[7] = {};
  double worst_depth = 0, worst_ratio = kInf, worst_band = 0, worst_depth_k = 0, worst_depth_q = 0;
  int eq4_negative = 0, eq4_overshoot = 0, eq4_overshoot_k0 = 0, eq4_overshoot_pivot = 0, eq4_from_s = 0,
      eq4_wasteful = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const double k = c.kq[0];
    const dvec3 n = n_of(c), q = q_of(c), v = v_of(c);
    const float stepf = res[i].step;
    ++kind_count[kind_of[i]];
    planar += std::abs(k) <= 1e-4;
    // (c) a number >= +0, +inf with the documented bits.
    if (std::isnan(stepf) || std::signbit(stepf)) {
      ++bad_value;
      ++kind_fail[kind_of[i]];
      continue;
    }
    if (std::isinf(stepf)) {
      ++infinite;
      bad_inf_bits += std::bit_cast<std::uint32_t>(stepf) != 0x7f800000u;
    }
    const double step = stepf;
    // quadric_step and quadric_in_empty_side agree: a positive step only from a point in E.
    side_step_bad += step > 0 && res[i].side == 0;
    zero_in_e += step == 0 && res[i].side != 0;
    const RaySampling s = sample_ray(k, n, q, v, step);
    bool failed = false;
    // (a) no sample before the step deeper in S than kSlack.
    if (s.worst_depth > worst_depth) {
      worst_depth = s.worst_depth;
      worst_depth_k = k;
      worst_depth_q = glm::length(q);
    }
    if (s.worst_depth > kSlack) {
      ++violations;
      failed = true;
      if (violations <= 5)
        ADD_FAILURE() << "overshoot: k = " << k << ", q = (" << q.x << ", " << q.y << ", " << q.z << "), n = (" << n.x
                      << ", " << n.y << ", " << n.z << "), v = (" << v.x << ", " << v.y << ", " << v.z
                      << "), step = " << step << ", entry = " << s.entry << ", depth " << s.worst_depth;
    }
    // (b) step >= 0.99 x the entry into S, for q in E.
    if (s.q_in_s) {
      ++from_s;
    } else {
      ++in_e_rays;
      const double target = s.entry < kInf ? s.entry : s.cap;
      const double sq = std::max(1.0, glm::length(q));
      if (s.entry < kInf) {
        ++finite_entries;
        exact += std::abs(step - s.entry) <= 1e-5 * s.entry + 1e-6 * sq;
        if (s.entry <= 10 * sq) {
          near_abs = std::max(near_abs, std::abs(step - s.entry) / sq);
          if (s.entry >= 1e-2 * sq) {
            near_low = std::min(near_low, step / s.entry);
            near_high = std::max(near_high, step / s.entry);
          }
        }
      }
      if (step >= 0.99 * target) {
        if (s.entry < kInf) worst_ratio = std::min(worst_ratio, step / s.entry);
      } else {
        const dvec3 p = q + step * v;
        const double d = distance_to_s(k, local(n, p)) / std::max(sq, glm::length(p));
        if (d <= kBand) {
          ++band;
          worst_band = std::max(worst_band, d);
        } else {
          ++wasteful;
          failed = true;
          if (wasteful <= 5)
            ADD_FAILURE() << "wasteful: k = " << k << ", q = (" << q.x << ", " << q.y << ", " << q.z << "), n = ("
                          << n.x << ", " << n.y << ", " << n.z << "), v = (" << v.x << ", " << v.y << ", " << v.z
                          << "), step = " << step << ", sampled entry = " << s.entry << ", distance to S " << d;
        }
      }
    }
    kind_fail[kind_of[i]] += failed;
    // Paper eq. (4), verbatim, against the same sampling.
    const double t4 = eq4_step(k, n, q, v);
    const double sc = std::max(1.0, glm::length(q));
    if (t4 < 0) {
      ++eq4_negative;
    } else if (s.q_in_s) {
      eq4_from_s += t4 > 0 && depth_in_s(k, local(n, q)) > kSlack * sc;
    } else if (t4 > s.entry * (1 + kSlack) + kSlack * sc) {
      ++eq4_overshoot;
      eq4_overshoot_k0 += k == 0;
      eq4_overshoot_pivot += k != 0 && kind_of[i] == 5;
    } else if (t4 < 0.99 * std::min(s.entry, s.cap)) {
      ++eq4_wasteful;
    }
  }
  EXPECT_EQ(bad_value, 0) << "NaN or negative steps";
  EXPECT_EQ(bad_inf_bits, 0);
  EXPECT_EQ(side_step_bad, 0) << "positive steps from points that quadric_in_empty_side puts in S";
  EXPECT_EQ(violations, 0);
  EXPECT_EQ(wasteful, 0);
  std::printf("  step: %zu rays (%d with |k| <= 1e-4; q in E on %d, in S on %d), %d infinite steps\n", cases.size(),
              planar, in_e_rays, from_s, infinite);
  std::printf("  step (a) conservative: %d violations; deepest sample in S before the step: %.3g of max(1,|q|,|p|) "
              "(slack %.0e; at k = %.9g, |q| = %.4g)\n",
              violations, worst_depth, kSlack, worst_depth_k, worst_depth_q);
  std::printf("  step (b) tight: %d wasteful; min step/entry outside the band %.6f; %d of %d finite entries within "
              "1e-5 relative or 1e-6 s; band (short step ending within %.0e of S): %d rays, worst %.3g\n",
              wasteful, worst_ratio, exact, finite_entries, kBand, band, worst_band);
  std::printf("  step accuracy for entries <= 10 s (s = max(1,|q|)): |step - entry| <= %.3g s; step/entry in [%.7f, "
              "%.7f] for entries in [0.01 s, 10 s]\n",
              near_abs, near_low, near_high);
  std::printf("  step (c): %d NaN/negative, %d infinities with other bits; side/step consistent: %d positive steps "
              "from S, %d zero steps from E (rounding at the boundary)\n",
              bad_value, bad_inf_bits, side_step_bad, zero_in_e);
  for (int j = 0; j < 7; ++j) std::printf("    %-15s %6d rays, %d failing\n", kinds[j], kind_count[j], kind_fail[j]);
  std::printf("  paper eq. (4) verbatim on the same rays (double, naive discriminant): %d negative (%.1f%%), %d "
              "overshoot from q in E (%d at k = 0, %d on rays through the pivot), %d positive steps from q inside S, "
              "%d shorter than 0.99 x entry\n",
              eq4_negative, 100.0 * eq4_negative / double(cases.size()), eq4_overshoot, eq4_overshoot_k0,
              eq4_overshoot_pivot, eq4_from_s, eq4_wasteful);
}

// quadric_k_for_point: the returned k keeps the point out of E and k + 1e-3 does not (largest), at
// several scales, on the axis, on the plane, behind and next to the pivot; -1 where no k is safe; and
// the builder's round trip (k from a 3D hit, then quadric_in_empty_side at that k). The paper's and the
// code's root rules are compared in double on the same points.
TEST_F(QuadricMathTest, KSolveIsSafeAndLargest) {
  Gen gen(77);
  std::vector<Case> cases;
  auto add = [&](double qx, double qy) {
    const float fx = float(std::abs(qx)), fy = float(qy);
    const dvec3 n = gen.pick(4) == 0 ? gen.axis() : gen.unit();
    const dvec3 q = double(fx) * gen.perpendicular(n) + double(fy) * n;
    cases.push_back(make_case(0, n, q, n, fx, fy));
  };
  for (int i = 0; i < 12000; ++i) {  // random points, scales 1e-6 .. 1e2, all around the pivot
    const double r = std::pow(10.0, gen.uni(-6, 2)), th = gen.uni(-std::numbers::pi / 2, std::numbers::pi / 2);
    add(r * std::cos(th), r * std::sin(th));
  }
  for (int i = 0; i < 2000; ++i) {  // on the axis (linear case), on the plane, next to the pivot
    const double r = std::pow(10.0, gen.uni(-6, 2));
    add(0, i % 2 ? r : -r);
    add(r, 0);
    const double rr = std::pow(10.0, gen.uni(-8, -3)), th = gen.uni(-std::numbers::pi / 2, std::numbers::pi / 2);
    add(rr * std::cos(th), rr * std::sin(th));
  }
  for (int i = 0; i < 2000; ++i) {  // next to the k = -1 and k = +1 circles (|q - (0, -+1/2)| = 1/2)
    const double th = gen.uni(0, std::numbers::pi), e = 1 + gen.uni(-1e-3, 1e-3);
    add(0.5 * std::sin(th) * e, (-0.5 + 0.5 * std::cos(th)) * e);
    add(0.5 * std::sin(th) * e, (0.5 - 0.5 * std::cos(th)) * e);
  }
  for (double qy : {0.25, 0.5, 0.75, 1.0, 2.0, 100.0})  // special axis points and tiny qx
    for (double s : {1.0, -1.0})
      for (double qx : {0.0, 1e-30, 1e-20, 1e-10, 1e-4}) add(qx, s * qy);
  add(0, 0);
  const auto res = evaluate(cases);

  int valid = 0, invalid = 0, unsafe = 0, not_largest = 0, bad_invalid = 0, builder_bad = 0, builder_band = 0;
  int builder_invalid_missed = 0, nan_count = 0;
  double worst_rel = 0, min_rel = kInf, worst_abs = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const double qx = cases[i].kq[1], qy = cases[i].kq[2];
    const float kf = res[i].kp;
    if (std::isnan(kf) || kf < -1 || kf > 1) {
      ++nan_count;
      continue;
    }
    const double k = kf;
    const Local l{qx * qx, qy};
    const double kbf = k_by_bisection(qx, qy);
    const double ball = qx * qx + qy * qy + qy;  // < 0: inside the open k = -1 ball behind
    const double scale = qx * qx + qy * qy + std::abs(qy);
    if (kbf == -kInf) {
      ++invalid;
      bad_invalid += k != -1;
      // The builder detects it: quadric_in_empty_side(k, n, q) at the returned k.
      if (ball < -1e-5 * scale) builder_invalid_missed += res[i].side_b == 0;
      continue;
    }
    ++valid;
    if (in_e(k, l)) {
      ++unsafe;
      if (unsafe <= 5) ADD_FAILURE() << "(" << qx << ", " << qy << "): k = " << k << " has the point in E";
    }
    if (k + 1e-3 <= 1 && !in_e(k + 1e-3, l)) {
      ++not_largest;
      if (not_largest <= 5)
        ADD_FAILURE() << "(" << qx << ", " << qy << "): k = " << k << " is not the largest (bisection " << kbf << ")";
    }
    const double gap = kbf - k;
    worst_abs = std::max(worst_abs, std::abs(gap));
    if (kbf != 0) {
      worst_rel = std::max(worst_rel, gap / std::abs(kbf));
      min_rel = std::min(min_rel, gap / std::abs(kbf));
    }
    // The builder's use: (qx, qy) recomputed from the 3D point in float, then the side at that k.
    if (res[i].side_b != 0) {
      if (ball > 1e-5 * scale)
        ++builder_bad;
      else
        ++builder_band;
    }
  }
  EXPECT_EQ(nan_count, 0);
  EXPECT_EQ(unsafe, 0);
  EXPECT_EQ(not_largest, 0);
  EXPECT_EQ(bad_invalid, 0) << "points inside the k = -1 ball must give -1";
  EXPECT_EQ(builder_bad, 0) << "quadric_in_empty_side(quadric_k_for_point(...)) flags a valid hit";
  EXPECT_EQ(builder_invalid_missed, 0);
  std::printf("  k solve: %zu points (%d valid, %d inside the k = -1 ball -> -1); %d unsafe, %d not largest; "
              "(k_bisection - k)/|k_bisection| in [%.3g, %.3g], max |k_bisection - k| %.3g\n",
              cases.size(), valid, invalid, unsafe, not_largest, min_rel, worst_rel, worst_abs);
  std::printf("  k solve, builder round trip (float qx, qy from q): %d valid hits flagged, %d within 1e-5 of the "
              "k = -1 ball flagged, %d invalid hits not flagged\n",
              builder_bad, builder_band, builder_invalid_missed);

  // Root rules, in double: paper ("the smaller solution"), code (larger for qy > 0, smaller otherwise =
  // the root with the sign of qy, implemented above), and "always the larger" for contrast.
  struct Rule {
    const char* name;
    int unsafe = 0, not_largest = 0, n = 0;
    double gap_sum = 0;
  } rules[3] = {{"paper: smaller root"}, {"code: sign(qy) root"}, {"larger root"}};
  int ahead = 0;
  for (const auto& c : cases) {
    const double qx = c.kq[1], qy = c.kq[2];
    if (qx == 0 || qy == 0) continue;
    const double kbf = k_by_bisection(qx, qy);
    if (kbf == -kInf) continue;
    const double a = qx * qx, b = 2 * (qy > 0 ? 1 : -1) * qy * qy - qy, cc = -qy * qy;
    const double sq = std::sqrt(b * b - 4 * a * cc);
    const double h = -0.5 * (b + std::copysign(sq, b));
    const double r1 = h / a, r2 = cc / h;
    const double lo = std::min(r1, r2), hi = std::max(r1, r2);
    const double pick[3] = {lo, qy > 0 ? hi : lo, hi};
    const Local l{qx * qx, qy};
    ahead += qy > 0;
    for (int j = 0; j < 3; ++j) {
      const double k = std::clamp(pick[j], -1.0, 1.0);
      ++rules[j].n;
      rules[j].unsafe += in_e(k - 1e-9, l);
      rules[j].not_largest += k + 1e-3 <= 1 && !in_e(k + 1e-3, l);
      rules[j].gap_sum += kbf - k;
    }
  }
  std::printf("    root rules on %d valid points with qx, qy != 0: %d ahead of the pivot (qy > 0), %d behind\n",
              rules[0].n, ahead, rules[0].n - ahead);
  for (const auto& r : rules)
    std::printf("    root rule %-22s %6d points: %5d unsafe (point in E), %5d not the largest k (by > 1e-3), "
                "mean (k_largest - k) %.4f\n",
                r.name, r.n, r.unsafe, r.not_largest, r.gap_sum / r.n);
  EXPECT_EQ(rules[1].unsafe, 0);
  EXPECT_EQ(rules[1].not_largest, 0);
}

// The k solve along a ray from the pivot, as the field's builder uses it to skip rays
// (quadric_k_floor_ahead, quadric_k_reach_behind; docs/quadric-math.md, section 6, "Along a ray").
// For rays in every direction c = dot(v, n) and bounds k_b in [-1, 0), against the bisection oracle
// at points t v, t from 1e-4 to 1e4 (conic units):
//   ahead (c > 0): every point's largest k, and quadric_k_for_point there, is at least the floor;
//   behind (c < 0): beyond the reach, every point's largest k, and quadric_k_for_point there, is at
//   least k_b (so the point is outside the k = -1 ball too); the reach is at least the distance where
//   the oracle's k crosses k_b (found by bisection in t), and the oracle's k at the reach exceeds k_b
//   by at most 2e-4 |k_b| + 2e-6 (the bound's own margin is 6.1e-5 |k_b| + 9.5e-7; near k's limit
//   behind, where k changes slowly with t, that margin moves the reach well beyond the crossing, which
//   the test prints); where it is +inf, the oracle's k stays below k_b + 1e-3 up to t = 1e4;
//   and the largest k never decreases along a ray behind and never increases along a ray ahead (the
//   builder's rule for a ray out of steps relies on it).
TEST_F(QuadricMathTest, KAlongARayIsBoundedAsTheBuilderSkipsRays) {
  Gen gen(91);
  struct Ray {
    double c, kb;
  };
  std::vector<Ray> rays;
  for (double c : {1.0, 0.999999, 0.5, 1e-6, -1e-6, -0.5, -0.999999, -1.0})
    for (double kb : {-1.0, -0.75, -0.5, -0.3, -0.1, -1e-3}) rays.push_back({c, kb});
  for (int i = 0; i < 1500; ++i) {
    const double c = double(float(gen.uni(-1, 1)));
    const double limit = -std::abs(c) / (1 + std::abs(c));  // k's limit behind, for bounds near it
    const double kb = gen.pick(4) == 0 ? double(float(limit * (1 + gen.uni(-0.05, 0.05))))
                                       : double(float(gen.uni(-1, 0)));
    rays.push_back({c, std::min(kb, -1e-6)});
  }
  constexpr int kSamples = 49;  // t = 10^(-4 + j/6)
  auto t_of = [](int j) { return std::pow(10.0, -4 + j / 6.0); };
  std::vector<Case> cases;
  for (const Ray& r : rays) {
    const double s = std::sqrt(std::max(0.0, 1 - r.c * r.c));
    for (int j = 0; j < kSamples; ++j) {
      const double t = t_of(j);
      Case cs = make_case(float(r.kb), dvec3(0, 0, 1), dvec3(0.0), dvec3(0, 0, 1), float(t * s), float(t * r.c));
      cs.kq[3] = float(r.c);
      cases.push_back(cs);
    }
  }
  const auto res = evaluate(cases);

  int floor_unsafe = 0, floor_unsafe_f32 = 0, reach_unsafe = 0, reach_unsafe_f32 = 0, reach_loose = 0;
  int missed_cut = 0, not_monotone = 0, finite = 0, ahead = 0;
  double worst_floor_gap = 0, worst_reach_ratio = 0;
  for (std::size_t r = 0; r < rays.size(); ++r) {
    const double c = double(float(rays[r].c)), kb = double(float(rays[r].kb));
    const double s = std::sqrt(std::max(0.0, 1 - c * c));
    const Result& first = res[r * kSamples];
    double prev = c > 0 ? kInf : -kInf, inf_k = kInf;
    for (int j = 0; j < kSamples; ++j) {
      const std::size_t i = r * kSamples + std::size_t(j);
      const double qx = cases[i].kq[1], qy = cases[i].kq[2];
      const double k = k_by_bisection(qx, qy);  // -inf inside the k = -1 ball
      const double kp = res[i].kp;
      if (c > 0 && qy > 0) {
        inf_k = std::min(inf_k, k);
        if (k < first.floor_ahead) ++floor_unsafe;
        if (kp < first.floor_ahead) ++floor_unsafe_f32;
      }
      if (c < 0 && qy < 0 && double(t_of(j)) >= first.reach_behind) {
        if (!(k >= kb)) ++reach_unsafe;
        if (!(kp >= kb)) ++reach_unsafe_f32;
      }
      if (c != 0 && qx > 0 && (c > 0 ? k > prev + 1e-12 : k < prev - 1e-12)) ++not_monotone;
      prev = k;
    }
    if (c > 0 && s > 0) {
      ++ahead;
      worst_floor_gap = std::max(worst_floor_gap, inf_k - first.floor_ahead);
    }
    if (c < 0 && s > 0) {
      auto k_at = [&](double t) { return k_by_bisection(t * s, t * c); };
      if (std::isinf(first.reach_behind)) {
        if (k_at(1e4) >= kb + 1e-3) ++missed_cut;
      } else {
        ++finite;
        double lo = 0, hi = double(first.reach_behind);  // the crossing, k_at(t) = kb, by bisection
        if (k_at(hi) >= kb) {
          for (int it = 0; it < 200; ++it) {
            const double mid = 0.5 * (lo + hi);
            (k_at(mid) >= kb ? hi : lo) = mid;
          }
          worst_reach_ratio = std::max(worst_reach_ratio, double(first.reach_behind) / hi);
          if (k_at(double(first.reach_behind)) - kb > 2e-4 * std::abs(kb) + 2e-6) ++reach_loose;
        } else {
          ++reach_unsafe;  // the reach itself is before the crossing
        }
      }
    }
  }
  EXPECT_EQ(floor_unsafe, 0) << "a point ahead with a largest k below quadric_k_floor_ahead";
  EXPECT_EQ(floor_unsafe_f32, 0) << "quadric_k_for_point below quadric_k_floor_ahead";
  EXPECT_EQ(reach_unsafe, 0) << "a point beyond quadric_k_reach_behind with a largest k below the bound";
  EXPECT_EQ(reach_unsafe_f32, 0) << "quadric_k_for_point below the bound beyond quadric_k_reach_behind";
  EXPECT_EQ(reach_loose, 0);
  EXPECT_EQ(missed_cut, 0);
  EXPECT_EQ(not_monotone, 0);
  EXPECT_GT(finite, 200);
  EXPECT_LT(worst_floor_gap, 1e-3);
  std::printf("  k along rays: %zu rays x %d points; ahead (%d rays): the floor is below every point's k by at "
              "most %.3g at t = 1e4; behind (%d finite reaches): reach / crossing at most %.6f; %d unsafe\n",
              rays.size(), kSamples, ahead, worst_floor_gap, finite, worst_reach_ratio,
              floor_unsafe + floor_unsafe_f32 + reach_unsafe + reach_unsafe_f32);
}

}  // namespace
}  // namespace qtrace
