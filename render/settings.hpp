#pragma once
// What a render is asked to do, and the checks every front end shares (render, bench, view): a
// bad value is a SettingsError whose message names the command-line option, since the options
// are the public form of these settings (docs/getting-started.md).
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "render/method.hpp"
#include "render/scene_shader.hpp"
#include "scenegen/scene.hpp"

namespace qtrace::render {

class SettingsError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The quadric field of the quadric methods (paper Sec. 5; docs/quadric-math.md).
struct FieldSettings {
  std::uint32_t resolution = 16;      // --field-res: grid points along the box's longest axis (the paper: 16)
  std::uint32_t rays = 4900;          // --field-rays: rays per grid point (the paper: 70 x 70)
  float k_margin = 0.02f;             // --field-margin: k is lowered by this after the min over the rays
  bool distance_unit = false;         // --field-unit: quadric length unit, false = world (paper), true = stored distance
  float phase1_threshold = 0.25f;     // --field-threshold: phase 1 ends at steps shorter than this many cells
  std::uint32_t build_steps = 256;    // sphere-tracing steps per build ray
  float hit_tolerance = 1e-3f;        // build rays stop this close to the surface, in cells
  // Rays that cannot lower their grid point's k are not traced, or not to the end: those of a point
  // that an earlier ray left without a quadric, and those that the k bounds along a ray rule out
  // (docs/tracers.md, "Rays the build does not trace"). The field is the same; false only for the
  // test that checks that.
  bool skip_rays = true;
  // With skip_rays, the ray pass of each layer of grid points first traces every pilot_stride-th
  // direction (a spread subset: the directions follow a curve over the sphere), then all of them, so
  // that the full pass starts from a min close to the final one and skips more rays (docs/tracers.md,
  // "The pilot rays"). The field is the same whatever the order; 0 or 1: no pilot.
  std::uint32_t pilot_stride = 64;
};

// --field-unit's values: "world" or "distance".
bool parse_field_unit(const std::string& text);
const char* field_unit_name(bool distance_unit);

struct RenderSettings {
  Method method = Method::sphere;
  std::uint32_t width = 640, height = 480;
  std::uint32_t max_iterations = 64;  // --iterations
  scene::Camera camera;
  bool shade = true;                  // write the shaded colour image (else normals and the AOV only)
  std::uint32_t tile = 512;           // --tile: tile edge in pixels; one dispatch per tile
  int repeat = 1;                     // --repeat: timed frames after one warm-up
  float relax_omega = 1.6f;           // relaxed sphere tracing (Keinert et al. 2014)
  float enhanced_omega = 0.95f;       // enhanced sphere tracing (Balint & Valasek 2018)
  bool allow_float64 = true;          // the ground truth runs in float64 when the device has shaderFloat64
  bool from_camera = false;           // --start: march from the eye (camera) instead of the box entry (box)
  bool prune = true;                  // --prune: evaluate each cell's pruned scene (not the ground truth)
  PruneMode prune_mode = PruneMode::tape;  // --prune-mode: how (docs/pruning.md)
  // Trace every pixel, also those whose rays cannot meet the scene's box (which are otherwise written
  // as misses without being traced); for the tests that compare both.
  bool trace_all_pixels = false;
  FieldSettings field;                // the quadric methods' field
  // Extra #defines for the render pass, for tests and experiments only (e.g. QT_TEST_TOLERANCE_SCALE,
  // glsl/tracers/common.glsl). Empty for every front end.
  std::vector<std::pair<std::string, std::string>> test_defines;
  // A folder laid out like glsl/ whose files replace the built-in shader library in the render pass
  // (engine::CompileRequest::library_dir; `qtrace bench --glsl-variant`). Empty for every other use.
  std::string glsl_dir;
};

// The widest pixel cone a render accepts: tan(fov_y / 2) / height, the slope of the cone tolerance
// eps(t) = t * slope (docs/tracers.md, "Tolerance"), at most 0.5, so that the tolerance ball at
// distance t never reaches more than halfway back to the eye. At slope 1 it reaches the eye, and
// every ray that approaches any surface after its first step counts as a hit (measured: 177.6
// degrees at 64 x 48 hits in every pixel, the reference in none). At 48 rows this allows fov_y up to
// 175.2 degrees, at 480 rows 179.5; the default 45 degrees passes at every height.
inline constexpr double kMaxPixelSlope = 0.5;

// The largest vertical field of view (degrees) that keeps the pixel slope within kMaxPixelSlope.
double max_fov_deg(std::uint32_t height);

// Throw SettingsError for a value outside its documented range.
void validate(const FieldSettings& field);
void validate_iterations(std::int64_t iterations);  // 1..1000000
void validate_repeat(std::int64_t repeat);          // 1..1000
void validate(const RenderSettings& settings);      // all of the above, tile, size, camera and pixel slope

}  // namespace qtrace::render
