#pragma once
// Looking inside the quadric field (`qtrace field`): the texels decoded exactly as the tracers decode
// them, their distribution, slices through the grid, and a check of every grid point's quadric
// against the exact SDF on the CPU: does the side that is promised to be empty really hold no solid?
// docs/quadric-math.md ("Inspecting a built field") describes the rules.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "render/quadric_field.hpp"
#include "render/settings.hpp"
#include "scenegen/scene.hpp"

namespace qtrace::render {

// One grid point as glsl/field/field.glsl's field_decode reads its texel (d, (2 + k) n), in float.
struct FieldPoint {
  float d = 0;         // the SDF at the grid point
  float k = -1;        // quadric shape in [-1, 1]; -1 where there is no quadric (what field_decode returns)
  glm::vec3 n{0.0f};   // unit axis towards the surface; (0, 0, 0) where there is no quadric
  bool valid = false;  // |(2 + k) n| >= 0.5: a usable quadric is stored
};

// texels: QuadricField::download(), rgba32f with x fastest, then y, then z.
std::vector<FieldPoint> decode_field(const std::vector<float>& texels);

// x + res.x * (y + res.y * z), the order of the texels.
std::size_t field_index(const FieldLayout& layout, glm::uvec3 i);
// The centre of grid point i (the pivot of its quadric), as field_point() in field.glsl but in double.
glm::dvec3 field_position(const FieldLayout& layout, glm::uvec3 i);
// The quadrics' length unit at a grid point whose stored distance is d (field_quadric_unit).
double field_unit(const FieldLayout& layout, const FieldSettings& settings, float d);

// k over the valid points (NaN where there are none), d over all of them.
struct FieldSummary {
  std::size_t points = 0, valid = 0, invalid = 0;
  std::size_t k_minus_one = 0;  // valid points with the narrowest quadric, k = -1
  double k_min = 0, k_median = 0, k_max = 0;
  double k_negative_share = 0;  // valid points with k < 0, over the valid points
  double d_min = 0, d_max = 0;
};
FieldSummary summarize_field(const std::vector<FieldPoint>& points);

// A slice of one quantity through the grid layer nearest the box centre along `axis` (0, 1, 2: the
// layer res[axis] / 2), as an image with row 0 at the top. Its axes: a slice across x shows z to the
// right and y up, across y x to the right and z up, across z x to the right and y up.
enum class FieldChannel { d, k };  // k is NaN where there is no quadric
struct FieldSlice {
  int width = 0, height = 0;
  std::uint32_t layer = 0;
  std::vector<float> values;
};
FieldSlice field_slice(const FieldLayout& layout, const std::vector<FieldPoint>& points, int axis, FieldChannel channel);

// ---- Verification ---------------------------------------------------------------------------------
// The side test of docs/quadric-math.md section 2 in double, in conic units: q (relative to the
// pivot, divided by the unit) lies in the open empty side E(k) of the quadric with unit axis n.
bool quadric_empty_side(double k, const glm::dvec3& n, const glm::dvec3& q);
// The largest k' <= k whose empty side does not hold q, found by bisection on the side test (E grows
// with k); NaN when q lies in E(-1), which no k removes. k itself when q is not in E(k).
double largest_k_without(double k, const glm::dvec3& n, const glm::dvec3& q);

// E must hold no surface. Points of E next to the pivot lie within the ball of radius |d| around it,
// on the pivot's side of the surface, and E is connected, so all of E must lie on that side: outside
// the solid for a grid point outside it (d >= 0), inside for one inside (d < 0). A sample on the
// other side is a failure of the quadric. The build only sees surface that its rays reach from the
// pivot, so each failure is also classified: seen from the pivot (the first surface point on the way
// from the pivot to the sample lies in E: the rays missed it between them) or behind surface that
// lies in S (the far side of a solid whose near side the rays found).
struct VerifySettings {
  std::uint32_t samples = 1000;  // points drawn inside E per valid grid point
  // A sample is on the other side when sign(d) * sdf < -tolerance; negative: the build's hit tolerance
  // (FieldSettings::hit_tolerance cells), within which a build ray already counts as on the surface.
  double tolerance = -1;
  std::uint64_t seed = 1;
  unsigned threads = 0;  // 0: std::thread::hardware_concurrency()
  // Draws per sample before giving up on a grid point whose E hardly meets the box.
  std::uint32_t max_draws_per_sample = 200;
};

struct PointVerification {
  std::size_t index = 0;        // field_index of the grid point
  std::uint32_t samples = 0;    // drawn inside E (fewer than asked when draws ran out)
  std::uint64_t draws = 0;      // candidates drawn from the proposal region
  std::uint32_t wrong_side = 0;   // of them on the other side of the surface than the grid point
  std::uint32_t unremovable = 0;  // of those, inside E(-1): no k removes them
  double extra_margin = 0;      // how much lower k must go for every removable one to leave E
  // Of the failures, those seen from the pivot: the first surface point on the segment from the
  // pivot to the sample lies in E as well (the others lie behind surface that is in S). The same
  // two numbers for those surface points.
  std::uint32_t seen = 0, seen_unremovable = 0;
  double seen_extra_margin = 0;
};

struct FieldVerification {
  std::uint32_t samples_per_point = 0;
  double tolerance = 0;
  std::size_t points_checked = 0;   // the valid grid points
  std::size_t points_short = 0;     // of them, those that got fewer samples than asked
  std::size_t points_failing = 0;   // of them, those with a sample on the wrong side
  std::uint64_t samples = 0, draws = 0, unremovable = 0;
  std::uint64_t wrong_side = 0;     // = inside_solid + outside_solid
  std::uint64_t inside_solid = 0;   // samples inside the solid, at grid points outside it (d >= 0)
  std::uint64_t outside_solid = 0;  // samples outside the solid, at grid points inside it (d < 0)
  double extra_margin = 0;          // the largest per-point extra_margin
  std::size_t points_seen = 0;      // points with a failure seen from the pivot
  std::uint64_t seen = 0, seen_unremovable = 0;
  double seen_extra_margin = 0;     // the largest per-point seen_extra_margin
  std::vector<PointVerification> failing;  // the failing points, by index
};

// Samples, for every valid grid point, points uniformly inside E within the grid's box (the box holds
// the whole solid, and a tracer's quadric step can run across it) and evaluates scene::sdf at each.
// Deterministic: each grid point has its own random stream, seeded from `seed` and its index, so
// the thread count does not change the result. `progress(done, total)` is called on the calling
// thread about every 100 ms; it may throw to cancel (the workers are joined first).
FieldVerification verify_field(const scene::Scene& scene, const FieldLayout& layout, const FieldSettings& settings,
                               const std::vector<FieldPoint>& points, const VerifySettings& verify,
                               const std::function<void(std::size_t, std::size_t)>& progress = {});

// ---- Report ---------------------------------------------------------------------------------------
struct FieldReportContext {
  std::string scene_file, scene_name, device, driver;
  int primitives = 0;
  std::string host_cpu;  // the host's CPU (tools/cli_common.hpp, host_cpu)
};
// The `qtrace field --stats` JSON: the grid, the settings, the build's costs, k's distribution and,
// when given, the verification with its failing points.
std::string field_stats_json(const FieldReportContext& ctx, const QuadricField& field,
                             const std::vector<FieldPoint>& points, const FieldSummary& summary,
                             const FieldVerification* verification);

}  // namespace qtrace::render
