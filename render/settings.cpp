#include "settings.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "render/camera.hpp"

namespace qtrace::render {

bool parse_field_unit(const std::string& text) {
  if (text == "world") return false;
  if (text == "distance") return true;
  throw SettingsError("--field-unit: 'world' or 'distance', got '" + text + "'");
}

const char* field_unit_name(bool distance_unit) { return distance_unit ? "distance" : "world"; }

void validate(const FieldSettings& f) {
  if (f.resolution < 3 || f.resolution > 256) throw SettingsError("--field-res: must be in 3..256");
  if (f.rays < 1 || f.rays > 1'000'000) throw SettingsError("--field-rays: must be in 1..1000000");
  if (!(f.k_margin >= 0 && f.k_margin <= 2)) throw SettingsError("--field-margin: must be in [0, 2]");
  if (!(f.phase1_threshold > 0 && f.phase1_threshold <= 100))
    throw SettingsError("--field-threshold: must be in (0, 100] cells");
}

void validate_iterations(std::int64_t iterations) {
  if (iterations < 1 || iterations > 1'000'000) throw SettingsError("--iterations: must be in 1..1000000");
}

void validate_repeat(std::int64_t repeat) {
  if (repeat < 1 || repeat > 1000) throw SettingsError("--repeat: must be in 1..1000");
}

double max_fov_deg(std::uint32_t height) { return 2.0 * std::atan(kMaxPixelSlope * height) * 180.0 / std::numbers::pi; }

void validate(const RenderSettings& s) {
  if (s.width < 1 || s.height < 1 || s.width > 16384 || s.height > 16384)
    throw SettingsError("--size: width and height must be in 1..16384");
  validate_iterations(s.max_iterations);
  validate_repeat(s.repeat);
  if (s.tile < 8 || s.tile > 16384) throw SettingsError("--tile: must be in 8..16384");
  try {
    camera_basis(s.camera);
  } catch (const std::invalid_argument& e) {
    throw SettingsError(e.what());
  }
  const double slope = camera_basis(s.camera).tan_half_fov / s.height;
  if (!(slope <= kMaxPixelSlope)) {
    throw SettingsError(fmt::format(
        "--fov: a field of view of {:g} degrees is too wide for an image {} pixels high: each pixel's cone "
        "tolerance would grow by {:.3g} per unit of distance (tan(fov/2) / height; at most {:g}, beyond which "
        "the tolerance reaches back towards the eye and every ray counts as a hit); at most {:.1f} degrees at "
        "this height (the --fov option or the scene's fov_y)",
        s.camera.fov_y_deg, s.height, slope, kMaxPixelSlope, std::floor(max_fov_deg(s.height) * 10) / 10));
  }
  if (uses_field(s.method)) validate(s.field);
}

}  // namespace qtrace::render
