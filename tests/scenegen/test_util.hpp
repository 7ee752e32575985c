#pragma once
// Helpers shared by the scenegen tests.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scenegen/scene.hpp"

namespace qtrace::scenegen_test {

// The source tree: $QTRACE_SOURCE_DIR (set by CTest) or the path configured at build time.
inline std::filesystem::path source_dir() {
  if (const char* env = std::getenv("QTRACE_SOURCE_DIR"); env && *env) return env;
  return QTRACE_SCENEGEN_TEST_SOURCE_DIR;
}

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Every scene that ships: scenes/**/*.json and scenes/**/*.csg, sorted.
inline std::vector<std::filesystem::path> shipped_scenes() {
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(source_dir() / "scenes")) {
    const auto ext = e.path().extension();
    if (e.is_regular_file() && (ext == ".json" || ext == ".csg")) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// tests/scenegen/golden/<path below scenes/, with '/' and '.' replaced by '_'>.glsl
inline std::string golden_name(const std::filesystem::path& scene) {
  std::string rel = std::filesystem::relative(scene, source_dir() / "scenes").generic_string();
  std::replace(rel.begin(), rel.end(), '/', '_');
  std::replace(rel.begin(), rel.end(), '.', '_');
  return rel + ".glsl";
}

// The InputError message of f(), or "" when f() does not throw one.
inline std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const scene::InputError& e) {
    return e.what();
  }
  return {};
}

inline std::string json_error(const std::string& text) {
  return input_error([&] { scene::parse_json_scene(text, "t.json"); });
}
inline std::string csg_error(const std::string& text) {
  return input_error([&] { scene::parse_csg_scene(text, "t.csg"); });
}

// Checks an error message: it starts with `where` ("t.json:3:14:"), holds every part, is one line.
inline ::testing::AssertionResult error_is(const std::string& message, const std::string& where,
                                           std::initializer_list<std::string> parts) {
  if (message.empty()) return ::testing::AssertionFailure() << "no InputError was thrown";
  if (message.find('\n') != std::string::npos) return ::testing::AssertionFailure() << "multi-line: " << message;
  if (message.rfind(where, 0) != 0) return ::testing::AssertionFailure() << "expected \"" << where << "...\", got: " << message;
  for (const std::string& p : parts) {
    if (message.find(p) == std::string::npos) {
      return ::testing::AssertionFailure() << "missing \"" << p << "\" in: " << message;
    }
  }
  return ::testing::AssertionSuccess();
}

// A scene file with `root` as the root node.
inline std::string scene_text(const std::string& root) { return "{\"qtrace_scene\": 1, \"root\": " + root + "}"; }

// n points uniform in the box grown by `grow` times its size on each side (deterministic).
inline std::vector<glm::dvec3> random_points(const scene::Aabb& box, int n, std::uint64_t seed, double grow = 0.25) {
  std::mt19937_64 rng(seed);
  const glm::dvec3 pad = grow * box.size() + glm::dvec3(1e-3);
  const glm::dvec3 lo = box.lo - pad, hi = box.hi + pad;
  std::vector<glm::dvec3> out;
  out.reserve(n);
  for (int i = 0; i < n; ++i) {
    glm::dvec3 p;
    for (int k = 0; k < 3; ++k) p[k] = std::uniform_real_distribution<double>(lo[k], hi[k])(rng);
    out.push_back(p);
  }
  return out;
}

}  // namespace qtrace::scenegen_test
