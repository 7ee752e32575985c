#pragma once
// The tracing methods (render/methods.def) and what derives from the table: names, lists, the
// tracer's GLSL, help text.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace qtrace::render {

// Method flags and knobs (the columns of methods.def).
inline constexpr std::uint32_t kMethodField = 1u;        // needs the quadric field
inline constexpr std::uint32_t kMethodGroundTruth = 2u;  // the reference the others are compared with
inline constexpr std::uint32_t kKnobRelaxOmega = 1u;
inline constexpr std::uint32_t kKnobEnhancedOmega = 2u;
inline constexpr std::uint32_t kKnobField = 4u;

enum class Method {
#define QT_METHOD(id, name, glsl_file, glsl_function, flags, knobs, view_key, summary) id,
#include "methods.def"
#undef QT_METHOD
};

struct MethodInfo {
  Method method;
  std::string_view name;           // the command-line name
  std::string_view glsl_file;      // under glsl/
  std::string_view glsl_function;  // TraceResult fn(Ray, TraceParams)
  std::uint32_t flags;
  std::uint32_t knobs;
  char view_key;
  std::string_view summary;
};

std::span<const MethodInfo> methods();  // in table order
const MethodInfo& method_info(Method m);
inline std::string_view method_name(Method m) { return method_info(m).name; }
inline bool uses_field(Method m) { return (method_info(m).flags & kMethodField) != 0; }
inline bool is_ground_truth(Method m) { return (method_info(m).flags & kMethodGroundTruth) != 0; }
std::optional<Method> parse_method(std::string_view name);

// Every method, in table order.
std::vector<Method> all_methods();
// The methods a benchmark compares with the ground truth: all but the ground truth.
std::vector<Method> benchmarked_methods();

// "sphere,relaxed" or "all" (every method; with ground_truth = false, every benchmarked one).
// Throws std::invalid_argument naming the unknown entry and the known names.
std::vector<Method> parse_method_list(std::string_view text, bool ground_truth = true);

// "sphere, relaxed, ..." (comma-separated names, table order).
std::string method_names(bool ground_truth = true);
// One line per method: "  name   summary", for --help.
std::string method_help(bool ground_truth = true);

// The generated "method.glsl" that render.comp includes: the tracer's file and QT_TRACE, its entry.
std::string method_glsl(Method m);

}  // namespace qtrace::render
