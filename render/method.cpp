#include "method.hpp"

#include <stdexcept>

namespace qtrace::render {
namespace {

constexpr MethodInfo kMethods[] = {
#define QT_METHOD(id, name, glsl_file, glsl_function, flags, knobs, view_key, summary) \
  {Method::id, name, glsl_file, glsl_function, flags, knobs, view_key, summary},
#include "methods.def"
#undef QT_METHOD
};

bool listed(const MethodInfo& m, bool ground_truth) { return ground_truth || !(m.flags & kMethodGroundTruth); }

}  // namespace

std::span<const MethodInfo> methods() { return kMethods; }

const MethodInfo& method_info(Method m) { return kMethods[static_cast<std::size_t>(m)]; }

std::optional<Method> parse_method(std::string_view name) {
  for (const auto& m : kMethods)
    if (m.name == name) return m.method;
  return std::nullopt;
}

std::vector<Method> all_methods() {
  std::vector<Method> out;
  for (const auto& m : kMethods) out.push_back(m.method);
  return out;
}

std::vector<Method> benchmarked_methods() {
  std::vector<Method> out;
  for (const auto& m : kMethods)
    if (listed(m, false)) out.push_back(m.method);
  return out;
}

std::vector<Method> parse_method_list(std::string_view text, bool ground_truth) {
  if (text == "all") return ground_truth ? all_methods() : benchmarked_methods();
  std::vector<Method> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string_view item = text.substr(start, comma == std::string_view::npos ? text.npos : comma - start);
    const auto m = parse_method(item);
    if (m && !listed(method_info(*m), ground_truth))
      throw std::invalid_argument("'" + std::string(item) +
                                  "' is the ground truth every method is compared with, not a method to benchmark");
    if (!m)
      throw std::invalid_argument("unknown method '" + std::string(item) + "' (known: " + method_names(ground_truth) +
                                  ", or all)");
    out.push_back(*m);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

std::string method_names(bool ground_truth) {
  std::string out;
  for (const auto& m : kMethods)
    if (listed(m, ground_truth)) out += (out.empty() ? "" : ", ") + std::string(m.name);
  return out;
}

std::string method_help(bool ground_truth) {
  std::string out;
  for (const auto& m : kMethods) {
    if (!listed(m, ground_truth)) continue;
    std::string name(m.name);
    name.resize(std::max<std::size_t>(name.size() + 1, 15), ' ');
    out += (out.empty() ? "  " : "\n  ") + name + std::string(m.summary);
  }
  return out;
}

std::string method_glsl(Method m) {
  const MethodInfo& info = method_info(m);
  return "// method.glsl: generated from render/methods.def for method \"" + std::string(info.name) +
         "\"\n#include \"" + std::string(info.glsl_file) + "\"\n#define QT_TRACE " + std::string(info.glsl_function) +
         "\n";
}

}  // namespace qtrace::render
