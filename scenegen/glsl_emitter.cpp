#include "glsl_emitter.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <functional>
#include <set>

#include <fmt/format.h>

#include "number_format.hpp"

namespace qtrace::scene {

std::string glsl_real(double x) {
  if (x < 0.0) return "-R(" + format_double(-x) + "lf)";
  return "R(" + format_double(x) + "lf)";
}

std::vector<std::string> glsl_library_files(const Scene& scene) {
  std::set<std::string> files;
  for (const Node& n : scene.nodes) {
    const std::string_view f = kind_info(n.kind).glsl_file;
    if (!f.empty()) files.insert(std::string(f));
  }
  return {files.begin(), files.end()};
}

namespace {

// Operands per statement when folding an n-ary operator: longer folds continue on new statements
// ("n0 = min(n0, ...);") so that no line or expression grows with the number of children.
constexpr std::size_t kFoldChunk = 8;

std::string vec3_literal(const glm::dvec3& v) {
  return fmt::format("rvec3({}, {}, {})", glsl_real(v.x), glsl_real(v.y), glsl_real(v.z));
}

std::string mat3_literal(const glm::dmat3& m) {
  // GLSL matrix constructors take columns, as glm stores them.
  std::string out = "rmat3(";
  for (int col = 0; col < 3; ++col)
    for (int row = 0; row < 3; ++row) out += (col || row ? ", " : "") + glsl_real(m[col][row]);
  return out + ")";
}

std::string color_literal(const glm::dvec3& c) {
  return fmt::format("vec3({}, {}, {})", format_double(c.x), format_double(c.y), format_double(c.z));
}

const char* radial_swizzle(Axis a) { return a == Axis::X ? "yz" : a == Axis::Y ? "xz" : "xy"; }
const char* axial_swizzle(Axis a) { return a == Axis::X ? "x" : a == Axis::Y ? "y" : "z"; }

std::uint64_t fnv1a(std::string_view text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

// The operand that leaves node i's parent operator unchanged: -1 for -inf (intersections and the
// first operand of differences), +1 for +inf (the others, which take the minimum of their children).
int neutral_sign(const Scene& s, int i) {
  const Node& n = s.nodes[static_cast<std::size_t>(i)];
  if (n.parent < 0) return 1;
  const Node& p = s.nodes[static_cast<std::size_t>(n.parent)];
  switch (p.kind) {
    case NodeKind::intersection:
    case NodeKind::smooth_intersection: return -1;
    case NodeKind::difference:
    case NodeKind::smooth_difference: return p.children.front() == i ? -1 : 1;
    default: return 1;
  }
}

class Emitter {
 public:
  Emitter(const Scene& scene, const EmitOptions& options)
      : s_(scene), options_(options), point_(scene.nodes.size()), color_(scene.nodes.size()),
        bit_(guard_bits(scene)) {
    guard_bits(scene, &bits_);
  }

  // The body of sdf() (color = false) or of sdf_color() (color = true).
  std::string function(bool color) {
    out_.clear();
    color_mode_ = color;
    if (options_.guards) {
      // The cell's mask of needed nodes, 128 bits per texel (glsl/prune/guards.glsl).
      line("uint qg_tree = qt_guard_tree(p);");
      for (int w = 0; w < (bits_ + 127) / 128; ++w) line(fmt::format("uvec4 qg{} = qt_guard_texel(qg_tree, {});", w, w));
    }
    // Iterative depth-first walk: point lines on entry (pre-order), value lines on exit.
    std::vector<std::pair<int, std::size_t>> stack;
    enter(0);
    stack.emplace_back(0, 0);
    while (!stack.empty()) {
      const int i = stack.back().first;
      const Node& n = s_.nodes[i];
      if (stack.back().second < n.children.size()) {
        const int c = n.children[stack.back().second++];
        enter(c);
        stack.emplace_back(c, 0);
      } else {
        leave(i);
        stack.pop_back();
      }
    }
    return out_;
  }

 private:
  const Scene& s_;
  EmitOptions options_;
  std::vector<std::string> point_;  // per node: the variable with the point its children see
  std::vector<std::string> color_;  // per node (colour pass): its colour expression
  std::vector<int> bit_;            // per node: its guard bit, or -1
  int bits_ = 0;
  std::string out_;
  bool color_mode_ = false;

  // The test of node i's guard bit, and its neutral value.
  std::string guard(int i) const {
    const int bit = bit_[static_cast<std::size_t>(i)];
    return fmt::format("(qg{}[{}] & {}u) != 0u", bit / 128, (bit / 32) % 4, 1u << (bit % 32));
  }
  std::string neutral(int i) const { return neutral_sign(s_, i) < 0 ? "-QT_GUARD_INF" : "QT_GUARD_INF"; }

  void line(const std::string& text) {
    out_ += "    ";
    out_ += text;
    out_ += '\n';
  }

  std::string value(int i) const { return "n" + s_.nodes[i].id; }
  std::string in_point(const Node& n) const { return n.parent < 0 ? std::string("p") : point_[n.parent]; }

  void enter(int i) {
    const Node& n = s_.nodes[i];
    const std::string p = in_point(n);
    if (!is_transform(n.kind)) {
      point_[i] = p;
      return;
    }
    const std::string name = "p" + n.id;
    const PointTransform& xf = n.xf;
    switch (xf.map) {
      case PointMap::Translate: line(fmt::format("rvec3 {} = {} - {};", name, p, vec3_literal(xf.offset))); break;
      case PointMap::Diagonal:
        line(fmt::format("rvec3 {} = {} * {};", name, p,
                         xf.uniform ? glsl_real(xf.diagonal.x) : vec3_literal(xf.diagonal)));
        break;
      case PointMap::Linear:
        line(xf.offset == glm::dvec3(0.0)
                 ? fmt::format("rvec3 {} = {} * {};", name, mat3_literal(xf.linear), p)
                 : fmt::format("rvec3 {} = {} * {} + {};", name, mat3_literal(xf.linear), p, vec3_literal(xf.offset)));
        break;
    }
    point_[i] = name;
  }

  // The operands of n's operator: children's values, negated for the subtracted ones.
  std::vector<std::string> terms(const Node& n) const {
    std::vector<std::string> t;
    const bool subtract = n.kind == NodeKind::difference || n.kind == NodeKind::smooth_difference;
    for (std::size_t j = 0; j < n.children.size(); ++j) {
      t.push_back((subtract && j > 0 ? "-" : "") + value(n.children[j]));
    }
    return t;
  }

  // Emits `real name = fold(terms)` as a left fold, kFoldChunk operands per statement. Returns the
  // expression that holds the result (the single expression itself when it fits one statement,
  // else the variable name, with the statements emitted).
  using Combine = std::function<std::string(const std::string&, const std::string&)>;
  std::string fold(const std::string& name, const std::vector<std::string>& t, const Combine& combine,
                   bool* emitted) {
    *emitted = false;
    std::string acc = t.front();
    for (std::size_t j = 1; j < t.size(); ++j) {
      acc = combine(acc, t[j]);
      if (j % kFoldChunk == 0 && j + 1 < t.size()) {
        line(fmt::format("{}{} = {};", *emitted ? "" : "real ", name, acc));
        *emitted = true;
        acc = name;
      }
    }
    if (*emitted) {
      line(fmt::format("{} = {};", name, acc));
      return name;
    }
    return acc;
  }

  // Emits `real name = wrap(fold(terms))`.
  void fold_line(const std::string& name, const std::vector<std::string>& t, const Combine& combine,
                 const std::function<std::string(const std::string&)>& wrap) {
    bool emitted = false;
    const std::string e = fold(name, t, combine, &emitted);
    if (emitted) {
      const std::string w = wrap(name);
      if (w != name) line(fmt::format("{} = {};", name, w));
    } else {
      line(fmt::format("real {} = {};", name, wrap(e)));
    }
  }

  static std::string min2(const std::string& a, const std::string& b) { return "min(" + a + ", " + b + ")"; }
  static std::string max2(const std::string& a, const std::string& b) { return "max(" + a + ", " + b + ")"; }

  std::string primitive(const Node& n) const {
    const std::string p = in_point(n);
    switch (n.kind) {
      case NodeKind::sphere: return fmt::format("sd_sphere({}, {})", p, glsl_real(n.r));
      case NodeKind::box: return fmt::format("sd_box({}, {})", p, vec3_literal(n.half_size));
      case NodeKind::cylinder:
        return fmt::format("sd_cylinder({}.{}, {}.{}, {}, {})", p, radial_swizzle(n.axis), p, axial_swizzle(n.axis),
                           glsl_real(n.r), glsl_real(n.half_h));
      case NodeKind::cone:
        return fmt::format("sd_cone({}.{}, {}.{}, {}, {}, {})", p, radial_swizzle(n.axis), p, axial_swizzle(n.axis),
                           glsl_real(n.r1), glsl_real(n.r2), glsl_real(n.half_h));
      case NodeKind::torus:
        return fmt::format("sd_torus({}.{}, {}.{}, {}, {})", p, radial_swizzle(n.axis), p, axial_swizzle(n.axis),
                           glsl_real(n.major), glsl_real(n.r));
      case NodeKind::plane: return fmt::format("sd_plane({}, {}, {})", p, vec3_literal(n.normal), glsl_real(n.d));
      default: return "";
    }
  }

  void leave(int i) {
    const Node& n = s_.nodes[i];
    const std::string name = value(i);
    const std::vector<std::string> t = terms(n);
    const auto same = [](const std::string& e) { return e; };
    const std::string k = glsl_real(n.k);
    switch (n.kind) {
      case NodeKind::sphere:
      case NodeKind::box:
      case NodeKind::cylinder:
      case NodeKind::cone:
      case NodeKind::torus:
      case NodeKind::plane: {
        if (!options_.guards) {
          line(fmt::format("real {} = {};", name, primitive(n)));
          break;
        }
        line(fmt::format("real {} = {};", name, neutral(i)));
        line(fmt::format("if ({}) {} = {};", guard(i), name, primitive(n)));
        break;
      }
      case NodeKind::union_: fold_line(name, t, min2, same); break;
      case NodeKind::intersection:
      case NodeKind::difference: fold_line(name, t, max2, same); break;
      case NodeKind::smooth_union:
        fold_line(name, t, [&](const std::string& a, const std::string& b) { return "op_smin(" + a + ", " + b + ", " + k + ")"; },
                  same);
        break;
      case NodeKind::smooth_intersection:
      case NodeKind::smooth_difference:
        fold_line(name, t, [&](const std::string& a, const std::string& b) { return "op_smax(" + a + ", " + b + ", " + k + ")"; },
                  same);
        break;
      case NodeKind::offset:
        fold_line(name, t, min2, [&](const std::string& e) {
          return n.r >= 0.0 ? e + " - " + glsl_real(n.r) : e + " + " + glsl_real(-n.r);
        });
        break;
      case NodeKind::complement:
        fold_line(name, t, min2, [&](const std::string& e) { return "-" + (t.size() > 1 ? "(" + e + ")" : e); });
        break;
      case NodeKind::translate:
      case NodeKind::rotate:
      case NodeKind::scale:
      case NodeKind::matrix:
        fold_line(name, t, min2, [&](const std::string& e) {
          if (n.xf.distance_scale == 1.0) return e;
          return (t.size() > 1 ? "(" + e + ")" : e) + " * " + glsl_real(n.xf.distance_scale);
        });
        break;
    }
    // A guarded operand that no needed primitive is below gets the neutral value (primitives above).
    if (options_.guards && !is_primitive(n.kind) && bit_[static_cast<std::size_t>(i)] >= 0)
      line(fmt::format("{} = {} ? {} : {};", name, guard(i), name, neutral(i)));
    if (color_mode_) leave_color(i, t);
  }

  // Colour rule (mirrored by cpu_reference.cpp): a primitive has its effective colour; any other
  // node takes the colour of its first child whose operand equals the node's selector value, where
  // the selector is the hard version of the node's operator over the operands: min for union,
  // offset, complement and transforms (the union of their children); max for intersection and
  // difference (with the subtracted operands negated). So a union shows the closest part, and an
  // intersection or difference the part whose surface bounds the solid (the cut face of a
  // difference shows the subtracted part's colour, as in OpenSCAD's preview). Smooth operators pick
  // like their hard versions (no colour blending). Ties go to the earlier child.
  void leave_color(int i, const std::vector<std::string>& t) {
    const Node& n = s_.nodes[i];
    if (n.uniform_color) {
      color_[i] = color_literal(n.subtree_color);
      return;
    }
    if (n.children.size() == 1) {
      color_[i] = color_[n.children.front()];
      return;
    }
    std::string selector = value(i);
    const bool hard = n.kind == NodeKind::union_ || n.kind == NodeKind::intersection || n.kind == NodeKind::difference;
    if (!hard) {
      const bool use_max = n.kind == NodeKind::smooth_intersection || n.kind == NodeKind::smooth_difference;
      const std::string m = "m" + n.id;
      bool emitted = false;
      const std::string e = fold(m, t, use_max ? max2 : min2, &emitted);
      if (!emitted) line(fmt::format("real {} = {};", m, e));
      selector = m;
    }
    std::string chain;
    for (std::size_t j = 0; j + 1 < n.children.size(); ++j) {
      chain += fmt::format("{} == {} ? {} : ", selector, t[j], color_[n.children[j]]);
    }
    chain += color_[n.children.back()];
    const std::string c = "c" + n.id;
    line(fmt::format("vec3 {} = {};", c, chain));
    color_[i] = c;
  }
};

}  // namespace

std::vector<int> guard_bits(const Scene& scene, int* count) {
  std::vector<int> bit(scene.nodes.size(), -1);
  int next = 0;
  for (std::size_t i = 0; i < scene.nodes.size(); ++i) {
    const Node& n = scene.nodes[i];
    const bool operand = n.parent >= 0 && scene.nodes[static_cast<std::size_t>(n.parent)].children.size() >= 2;
    if (is_primitive(n.kind) || operand) bit[i] = next++;
  }
  if (count) *count = next;
  return bit;
}

std::string emit_glsl(const Scene& scene, EmitStats* stats, const EmitOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (scene.nodes.empty()) throw std::invalid_argument("emit_glsl: the scene has no nodes");

  Emitter emitter(scene, options);
  std::string body;
  body += "real sdf(rvec3 p) {\n";
  body += emitter.function(false);
  body += "    return n0;\n}\n\n";
  body += "#if QT_SCENE_COLOR\n";
  body += "vec3 sdf_color(rvec3 p) {\n";
  if (scene.root().uniform_color) {
    body += "    return " + color_literal(scene.root().subtree_color) + ";\n";
  } else {
    const std::string color_body = emitter.function(true);
    body += color_body;
    body += "    return c0;\n";
  }
  body += "}\n#endif\n";

  const Aabb& b = scene.bounds;
  std::string out;
  out += "// scene.glsl: generated by qtrace scenegen (scene format 1). Do not edit.\n";
  out += fmt::format("// tree hash {:016x}: {} primitives, {} operators and transforms, depth {}\n", fnv1a(body),
                     scene.primitive_count, scene.operator_count, scene.max_depth);
  out += fmt::format("// bounds: lo ({}, {}, {}), hi ({}, {}, {})\n", format_double(b.lo.x), format_double(b.lo.y),
                     format_double(b.lo.z), format_double(b.hi.x), format_double(b.hi.y), format_double(b.hi.z));
  out += "// Include through scene_api.glsl only: it defines real, rvec2, rvec3, rmat3, R() and\n";
  out += "// QT_SCENE_COLOR, and includes this file once per precision.\n";
  if (options.guards) out += "// Guarded by the pruning grid's masks (glsl/prune/guards.glsl): float32 only.\n";
  for (const std::string& f : glsl_library_files(scene)) out += "#include \"" + f + "\"\n";
  out += "\n";
  out += body;

  if (stats) {
    stats->milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    stats->bytes = out.size();
    stats->primitives = scene.primitive_count;
    stats->operators = scene.operator_count;
  }
  return out;
}

}  // namespace qtrace::scene
