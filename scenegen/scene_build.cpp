#include "scene_build.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

namespace qtrace::scene::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- Box arithmetic --------------------------------------------------------------------------------
Aabb hull(const Aabb& a, const Aabb& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {glm::min(a.lo, b.lo), glm::max(a.hi, b.hi)};
}

Aabb intersect(const Aabb& a, const Aabb& b) { return {glm::max(a.lo, b.lo), glm::min(a.hi, b.hi)}; }

Aabb grow(const Aabb& a, double delta) {
  if (a.empty()) return a;
  return {a.lo - glm::dvec3(delta), a.hi + glm::dvec3(delta)};
}

// Transformed boxes get a relative pad of a few ulps: the evaluation maps points with the rounded
// inverse, so a point exactly on a transformed face may land a rounding error outside.
Aabb pad(const Aabb& a) {
  if (a.empty()) return a;
  Aabb out = a;
  for (int i = 0; i < 3; ++i) {
    const double m = std::max(std::abs(std::isfinite(a.lo[i]) ? a.lo[i] : 0.0),
                              std::abs(std::isfinite(a.hi[i]) ? a.hi[i] : 0.0));
    const double e = 1e-12 * (m + a.diagonal());
    out.lo[i] -= e;
    out.hi[i] += e;
  }
  return out;
}

// The bounds of a node whose solid is the union of its children (operators and transforms apply
// to the union of their children). slack: see Node::bounds_slack.
struct Bounded {
  Aabb box;
  double slack = 1.0;
};

Bounded children_union(const Scene& s, const Node& n) {
  Bounded out;
  for (int c : n.children) {
    out.box = hull(out.box, s.nodes[c].bounds);
    out.slack = std::min(out.slack, s.nodes[c].bounds_slack);
  }
  return out;
}

// Bounds of one node from its children's bounds. Invariant, for every node with SDF f, box B and
// slack c in (0, 1]:  f(x) >= c * dist(x, B) for every x outside B  (so f > 0 outside B: B holds
// the solid). Exact primitives have c = 1. Each rule below keeps the invariant:
//   min (union):          B = hull,          c = min c_i
//   max (intersection):   B = intersection,  c = min c_i / sqrt(min(n, 3))   (a box intersection
//                         is at most sqrt(3) times farther than the farthest box, one axis each)
//   max(a, -b, ...):      B = B_a,           c = c_a
//   f - r (offset r > 0): B grown by r / c   (the distance to a box grown by e is e less)
//   smin_k(a, b) >= min(a, b) - k/4: like an offset by k/4 of the hull; smax_k >= max
//   f(M^-1 (x - t)) * s:  B = AABB(M B + t), c *= sigma_min / sigma_max of M
//   -f (complement):      B = everything (no bound is known)
Bounded node_bounds(const Scene& s, const Node& n) {
  auto axis_box = [&](double radial, double axial) {
    glm::dvec3 h(radial);
    h[static_cast<int>(n.axis)] = axial;
    return Aabb{-h, h};
  };
  switch (n.kind) {
    case NodeKind::sphere: return {Aabb{glm::dvec3(-n.r), glm::dvec3(n.r)}, 1.0};
    case NodeKind::box: return {Aabb{-n.half_size, n.half_size}, 1.0};
    case NodeKind::cylinder: return {axis_box(n.r, n.half_h), 1.0};
    case NodeKind::cone: return {axis_box(std::max(n.r1, n.r2), n.half_h), 1.0};
    case NodeKind::torus: return {axis_box(n.major + n.r, n.r), 1.0};
    case NodeKind::plane: {
      // An axis-aligned half-space bounds one side; any other plane bounds nothing.
      Aabb box = Aabb::everything();
      for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        if (n.normal[j] == 0.0 && n.normal[k] == 0.0) {
          if (n.normal[i] > 0.0) box.hi[i] = n.d / n.normal[i];
          if (n.normal[i] < 0.0) box.lo[i] = n.d / n.normal[i];
        }
      }
      return {box, 1.0};
    }
    case NodeKind::union_: return children_union(s, n);
    case NodeKind::intersection:
    case NodeKind::smooth_intersection: {
      Bounded out{Aabb::everything(), 1.0};
      for (int c : n.children) {
        out.box = intersect(out.box, s.nodes[c].bounds);
        out.slack = std::min(out.slack, s.nodes[c].bounds_slack);
      }
      const double count = static_cast<double>(std::min<std::size_t>(n.children.size(), 3));
      out.slack /= std::sqrt(count);
      // Disjoint boxes: the solid is empty. Any child's box stays valid (max >= each child).
      if (out.box.empty()) return {s.nodes[n.children.front()].bounds, s.nodes[n.children.front()].bounds_slack};
      return out;
    }
    case NodeKind::difference:
    case NodeKind::smooth_difference: {
      const Node& first = s.nodes[n.children.front()];
      return {first.bounds, first.bounds_slack};
    }
    case NodeKind::smooth_union: {
      // smin is folded left: every fold step may lower the value by up to k/4.
      Bounded acc{s.nodes[n.children.front()].bounds, s.nodes[n.children.front()].bounds_slack};
      for (std::size_t j = 1; j < n.children.size(); ++j) {
        const Node& c = s.nodes[n.children[j]];
        acc.box = hull(acc.box, c.bounds);
        acc.slack = std::min(acc.slack, c.bounds_slack);
        acc.box = grow(acc.box, 0.25 * n.k / acc.slack);
      }
      return acc;
    }
    case NodeKind::offset: {
      Bounded u = children_union(s, n);
      if (n.r > 0.0) u.box = grow(u.box, n.r / u.slack);
      return u;
    }
    case NodeKind::complement: return {Aabb::everything(), 1.0};
    case NodeKind::translate:
    case NodeKind::rotate:
    case NodeKind::scale:
    case NodeKind::matrix: {
      Bounded u = children_union(s, n);
      const glm::dvec3 sv = singular_values(n.xf.forward_linear);
      u.box = n.xf.map == PointMap::Translate ? Aabb{u.box.lo + n.xf.forward_offset, u.box.hi + n.xf.forward_offset}
                                              : pad(transform_box(u.box, n.xf.forward_linear, n.xf.forward_offset));
      if (n.xf.map != PointMap::Translate) u.slack *= sv.x / sv.z;
      return u;
    }
  }
  return {Aabb::everything(), 1.0};
}

bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite(const glm::dmat3& m) { return finite(m[0]) && finite(m[1]) && finite(m[2]); }

// What a transform node's children see, composed from the root down. Each literal passes its own
// checks, but products do not: five nested scales of 1e9 scale by 1e45, and a matrix of 1e-120 has
// an inverse of 1e120 that float32 (and format_double) cannot hold.
struct Composed {
  glm::dmat3 to_scene{1.0};      // linear part of the map from this frame to the scene's frame
  double distance_scale = 1.0;   // product of the distance scales above
};

Composed compose(const Node& n, const Composed& above) {
  if (!is_transform(n.kind)) return above;
  const PointTransform& xf = n.xf;
  const Composed c{above.to_scene * xf.forward_linear, above.distance_scale * xf.distance_scale};
  const std::string_view what = keyword(n.kind);
  const glm::dvec3 sv = finite(c.to_scene) ? singular_values(c.to_scene) : glm::dvec3(kInf);
  if (!(sv.x >= kMinComposedScale && sv.z <= kMaxComposedScale)) {
    // A singular value below about 1e-150 of the largest underflows in A^T A and reads as 0.
    const std::string smallest = sv.x > 0.0 ? fmt::format("{:.3g}", sv.x) : fmt::format("less than {:.3g}", 1e-150 * sv.z);
    throw_input_error(n.loc,
                      fmt::format("this {}, composed with the transforms above it, scales by {} to {:.3g} (the "
                                  "singular values of the composed map); composed scales must lie within [{:g}, {:g}] "
                                  "of the scene's units, so that float32 evaluation keeps its precision",
                                  what, smallest, sv.z, kMinComposedScale, kMaxComposedScale),
                      shorten_path(n.where));
  }
  if (!(sv.z <= kMaxComposedStretch * sv.x)) {
    throw_input_error(n.loc,
                      fmt::format("this {}, composed with the transforms above it, stretches one direction {:.3g} times "
                                  "more than another (composed singular values {:.3g} to {:.3g}; at most {:g} is "
                                  "allowed, so that float32 evaluation keeps its precision)",
                                  what, sv.z / sv.x, sv.x, sv.z, kMaxComposedStretch),
                      shorten_path(n.where));
  }
  // Implied by the range above; checked so that no literal of the generated code and no later
  // formula meets an inverse or a distance scale that is infinite, zero or subnormal.
  if (!finite(xf.linear) || !finite(xf.diagonal) || !finite(xf.offset) || !finite(xf.forward_offset) ||
      !std::isnormal(xf.distance_scale) || !finite(glm::inverse(c.to_scene)) || !std::isnormal(c.distance_scale)) {
    throw_input_error(n.loc, fmt::format("this {}, composed with the transforms above it, cannot be inverted", what),
                      shorten_path(n.where));
  }
  return c;
}

int flatten(DraftNode& draft, int parent, int depth, const std::string& id, const glm::dvec3& inherited,
            const Composed& above, Scene& scene) {
  if (depth > kMaxDepth) {
    throw_input_error(draft.node.loc, fmt::format("nodes nested deeper than {} levels (the limit)", kMaxDepth),
                      shorten_path(draft.node.where));
  }
  const int index = static_cast<int>(scene.nodes.size());
  scene.nodes.push_back(std::move(draft.node));
  {
    Node& n = scene.nodes.back();
    n.parent = parent;
    n.depth = depth;
    n.id = id;
    n.children.clear();
    n.effective_color = n.color.value_or(inherited);
    const bool primitive = is_primitive(n.kind);
    if (primitive != draft.children.empty()) {
      throw_input_error(n.loc, primitive ? "a primitive cannot have children" : "this node needs at least one child",
                        shorten_path(n.where));
    }
  }
  const glm::dvec3 color = scene.nodes[index].effective_color;
  const Composed composed = compose(scene.nodes[index], above);
  for (std::size_t j = 0; j < draft.children.size(); ++j) {
    const int child =
        flatten(draft.children[j], index, depth + 1, id + "_" + std::to_string(j), color, composed, scene);
    scene.nodes[index].children.push_back(child);
  }
  draft.children.clear();
  return index;
}

}  // namespace

void NodeCounter::add(const Node& node) {
  if (++nodes_ > kMaxNodes) {
    throw_input_error(node.loc, fmt::format("more than {} nodes (the limit)", kMaxNodes), shorten_path(node.where));
  }
  if (is_primitive(node.kind) && ++primitives_ > kMaxPrimitives) {
    throw_input_error(node.loc, fmt::format("more than {} primitives (the limit)", kMaxPrimitives),
                      shorten_path(node.where));
  }
}

void finalize(DraftNode&& root, Scene& scene) {
  scene.nodes.clear();
  flatten(root, -1, 1, "0", default_color(), Composed{}, scene);

  scene.primitive_count = 0;
  scene.operator_count = 0;
  scene.max_depth = 0;
  for (std::size_t i = scene.nodes.size(); i-- > 0;) {
    Node& n = scene.nodes[i];
    scene.max_depth = std::max(scene.max_depth, n.depth);
    if (is_primitive(n.kind)) {
      ++scene.primitive_count;
      n.uniform_color = true;
      n.subtree_color = n.effective_color;
    } else {
      ++scene.operator_count;
      const Node& first = scene.nodes[n.children.front()];
      n.uniform_color = true;
      n.subtree_color = first.subtree_color;
      for (int c : n.children) {
        const Node& child = scene.nodes[c];
        if (!child.uniform_color || child.subtree_color != first.subtree_color) n.uniform_color = false;
      }
    }
    const Bounded b = node_bounds(scene, n);
    n.bounds = b.box;
    n.bounds_slack = b.slack;
  }
  scene.bounds = scene.nodes.front().bounds;
  if (!scene.bounds.finite()) {
    const Node& r = scene.nodes.front();
    throw_input_error(r.loc,
                      "the scene is unbounded: a plane or a complement must be intersected with, or subtracted "
                      "from, a bounded solid",
                      shorten_path(r.where));
  }
}

// ---- Transforms ------------------------------------------------------------------------------------
PointTransform make_translate(const glm::dvec3& v) {
  PointTransform xf;
  xf.map = PointMap::Translate;
  xf.offset = v;
  xf.forward_offset = v;
  return xf;
}

glm::dmat3 rotation_matrix(const glm::dvec3& u, double degrees) {
  double turn = std::fmod(degrees, 360.0);
  if (turn < 0.0) turn += 360.0;
  double c = 0.0, s = 0.0;
  if (turn == 0.0) {
    c = 1.0;
  } else if (turn == 90.0) {
    s = 1.0;
  } else if (turn == 180.0) {
    c = -1.0;
  } else if (turn == 270.0) {
    s = -1.0;
  } else {
    const double rad = turn * (std::numbers::pi / 180.0);
    c = std::cos(rad);
    s = std::sin(rad);
  }
  // Rodrigues: R = c I + s [u]x + (1 - c) u u^T. glm is column-major: m[col][row].
  const double t = 1.0 - c;
  glm::dmat3 m(1.0);
  const double cross[3][3] = {{0.0, -u.z, u.y}, {u.z, 0.0, -u.x}, {-u.y, u.x, 0.0}};  // [row][col]
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      m[col][row] = (row == col ? c : 0.0) + s * cross[row][col] + t * u[row] * u[col];
    }
  }
  return m;
}

PointTransform make_rotate(const glm::dvec3& unit_axis, double degrees) {
  PointTransform xf;
  xf.map = PointMap::Linear;
  xf.forward_linear = rotation_matrix(unit_axis, degrees);
  xf.linear = glm::transpose(xf.forward_linear);
  return xf;
}

PointTransform make_scale(const glm::dvec3& s) {
  PointTransform xf;
  xf.map = PointMap::Diagonal;
  xf.diagonal = glm::dvec3(1.0) / s;
  xf.uniform = s.x == s.y && s.y == s.z;
  xf.distance_scale = std::min({s.x, s.y, s.z});
  xf.forward_linear = glm::dmat3(s.x, 0.0, 0.0, 0.0, s.y, 0.0, 0.0, 0.0, s.z);
  return xf;
}

PointTransform make_affine(const glm::dmat3& a, const glm::dvec3& t, const SourceLoc& loc, const std::string& where) {
  if (a == glm::dmat3(1.0)) return make_translate(t);
  const glm::dvec3 sv = singular_values(a);
  if (!(sv.x > 0.0) || !(sv.z / sv.x <= kMaxComposedStretch)) {
    throw_input_error(loc,
                      fmt::format("the matrix is singular or nearly so (singular values {:.3g}, {:.3g}, {:.3g}; the "
                                  "largest may be at most 1e6 times the smallest)",
                                  sv.x, sv.y, sv.z),
                      shorten_path(where));
  }
  const bool diagonal = a[0][1] == 0.0 && a[0][2] == 0.0 && a[1][0] == 0.0 && a[1][2] == 0.0 && a[2][0] == 0.0 &&
                        a[2][1] == 0.0;
  if (diagonal && t == glm::dvec3(0.0) && a[0][0] > 0.0 && a[1][1] > 0.0 && a[2][2] > 0.0) {
    return make_scale(glm::dvec3(a[0][0], a[1][1], a[2][2]));
  }
  PointTransform xf;
  xf.map = PointMap::Linear;
  xf.forward_linear = a;
  xf.forward_offset = t;
  xf.linear = glm::inverse(a);
  xf.offset = -(xf.linear * t);
  const bool rigid = std::abs(sv.x - 1.0) <= 1e-12 && std::abs(sv.z - 1.0) <= 1e-12;
  xf.distance_scale = rigid ? 1.0 : sv.x;
  return xf;
}

glm::dvec3 singular_values(const glm::dmat3& input) {
  // A^T A squares the entries, and 1e-200 squared underflows: tiny or huge matrices are scaled by
  // their largest entry first (others are not, so that their results stay bit-identical).
  double largest = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) largest = std::max(largest, std::abs(input[i][j]));
  if (!(largest > 0.0) || !std::isfinite(largest)) return glm::dvec3(largest);
  const double scale = largest < 1e-100 || largest > 1e100 ? largest : 1.0;
  const glm::dmat3 a = input / scale;
  // Cyclic Jacobi on the symmetric B = A^T A; its eigenvalues are the squared singular values.
  const glm::dmat3 bm = glm::transpose(a) * a;
  double m[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m[i][j] = bm[j][i];
  for (int sweep = 0; sweep < 64; ++sweep) {
    const double off = m[0][1] * m[0][1] + m[0][2] * m[0][2] + m[1][2] * m[1][2];
    const double diag = m[0][0] * m[0][0] + m[1][1] * m[1][1] + m[2][2] * m[2][2];
    if (off <= 1e-32 * diag || off == 0.0) break;
    for (int p = 0; p < 2; ++p) {
      for (int q = p + 1; q < 3; ++q) {
        if (m[p][q] == 0.0) continue;
        const double theta = (m[q][q] - m[p][p]) / (2.0 * m[p][q]);
        const double t = (theta >= 0.0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0);
        const double s = t * c;
        for (int k = 0; k < 3; ++k) {  // columns p, q: M J
          const double mkp = m[k][p], mkq = m[k][q];
          m[k][p] = c * mkp - s * mkq;
          m[k][q] = s * mkp + c * mkq;
        }
        for (int k = 0; k < 3; ++k) {  // rows p, q: J^T (M J)
          const double mpk = m[p][k], mqk = m[q][k];
          m[p][k] = c * mpk - s * mqk;
          m[q][k] = s * mpk + c * mqk;
        }
      }
    }
  }
  double ev[3] = {std::max(m[0][0], 0.0), std::max(m[1][1], 0.0), std::max(m[2][2], 0.0)};
  std::sort(ev, ev + 3);
  return scale * glm::dvec3(std::sqrt(ev[0]), std::sqrt(ev[1]), std::sqrt(ev[2]));
}

Aabb transform_box(const Aabb& box, const glm::dmat3& a, const glm::dvec3& t) {
  if (box.empty()) return box;
  Aabb out;
  for (int i = 0; i < 3; ++i) {
    double lo = t[i], hi = t[i];
    for (int j = 0; j < 3; ++j) {
      const double aij = a[j][i];  // row i, column j
      if (aij == 0.0) continue;
      const double x = aij * box.lo[j], y = aij * box.hi[j];
      lo += std::min(x, y);
      hi += std::max(x, y);
    }
    out.lo[i] = lo;
    out.hi[i] = hi;
  }
  return out;
}

// ---- Numbers ---------------------------------------------------------------------------------------
double parse_decimal(std::string_view literal, const SourceLoc& loc, std::string_view path) {
  const auto too_small = [&] {
    throw_input_error(loc,
                      fmt::format("number {} is too small to represent: it is not 0 but below {:g}, the smallest "
                                  "normal double, so it would lose its digits (write 0 if zero is meant)",
                                  quote(literal), std::numeric_limits<double>::min()),
                      path);
  };
  double value = 0.0;
  const auto [end, ec] = std::from_chars(literal.data(), literal.data() + literal.size(), value);
  if (ec == std::errc() && end == literal.data() + literal.size()) {
    if (value == 0.0 || std::isnormal(value)) return value;
    too_small();
  }
  if (ec != std::errc::result_out_of_range) throw_input_error(loc, fmt::format("invalid number {}", quote(literal)), path);
  // Out of range: the decimal exponent of the first non-zero digit says overflow or underflow.
  const std::size_t e = literal.find_first_of("eE");
  const std::string_view mantissa = literal.substr(0, e);
  long long exponent = 0;
  if (e != std::string_view::npos) {
    std::size_t i = e + 1;
    const bool negative = i < literal.size() && literal[i] == '-';
    if (i < literal.size() && (literal[i] == '-' || literal[i] == '+')) ++i;
    for (; i < literal.size() && exponent < 100000; ++i) exponent = exponent * 10 + (literal[i] - '0');
    if (negative) exponent = -exponent;
  }
  const std::size_t dot = std::min(mantissa.find('.'), mantissa.size());
  const std::size_t first = mantissa.find_first_of("123456789");
  const long long magnitude =
      first == std::string_view::npos ? 0
      : first < dot                   ? static_cast<long long>(dot - first - 1) + exponent
                                      : exponent - static_cast<long long>(first - dot);
  if (magnitude > 0) {
    throw_input_error(loc,
                      fmt::format("number {} is too large (it would be infinite); every number must be finite",
                                  quote(literal)),
                      path);
  }
  too_small();
  return 0.0;  // not reached
}

// ---- Message helpers -------------------------------------------------------------------------------
namespace {

// The length of the valid UTF-8 sequence at the start of s and its code point, or 0 when the first
// byte does not start one (a stray continuation byte, an overlong form, a surrogate, > U+10FFFF,
// a truncated sequence).
std::size_t utf8_sequence(std::string_view s, char32_t* cp) {
  const auto b = [&](std::size_t i) { return static_cast<unsigned char>(s[i]); };
  const unsigned char c = b(0);
  std::size_t n = 0;
  char32_t v = 0, min = 0;
  if (c < 0x80) {
    *cp = c;
    return 1;
  } else if ((c & 0xE0) == 0xC0) {
    n = 2, v = c & 0x1F, min = 0x80;
  } else if ((c & 0xF0) == 0xE0) {
    n = 3, v = c & 0x0F, min = 0x800;
  } else if ((c & 0xF8) == 0xF0) {
    n = 4, v = c & 0x07, min = 0x10000;
  } else {
    return 0;
  }
  if (s.size() < n) return 0;
  for (std::size_t i = 1; i < n; ++i) {
    if ((b(i) & 0xC0) != 0x80) return 0;
    v = (v << 6) | (b(i) & 0x3F);
  }
  if (v < min || v > 0x10FFFF || (v >= 0xD800 && v <= 0xDFFF)) return 0;
  *cp = v;
  return n;
}

// Code points that change how a terminal shows the rest of the line: C0, DEL, C1, and the
// bidirectional and line-separator controls.
bool is_control(char32_t cp) {
  return cp < 0x20 || (cp >= 0x7F && cp <= 0x9F) || cp == 0x061C || cp == 0x200E || cp == 0x200F ||
         (cp >= 0x2028 && cp <= 0x202E) || (cp >= 0x2066 && cp <= 0x2069);
}

}  // namespace

std::string printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    char32_t cp = 0;
    const std::size_t n = utf8_sequence(text.substr(i), &cp);
    if (n == 0) {
      out += fmt::format("\\x{:02x}", static_cast<unsigned char>(text[i]));
      ++i;
      continue;
    }
    if (is_control(cp)) {
      out += cp < 0x80 ? fmt::format("\\x{:02x}", static_cast<unsigned>(cp)) : fmt::format("\\u{:04x}", static_cast<unsigned>(cp));
    } else {
      out.append(text.substr(i, n));
    }
    i += n;
  }
  return out;
}

std::string describe_character(std::string_view rest) {
  if (rest.empty()) return "end of file";
  if (rest.front() == '\n') return "end of line";
  char32_t cp = 0;
  if (utf8_sequence(rest, &cp) == 0) return fmt::format("byte 0x{:02x} (not UTF-8)", static_cast<unsigned char>(rest.front()));
  if (cp >= 0x20 && cp < 0x7F) return fmt::format("'{}'", static_cast<char>(cp));
  return fmt::format("character U+{:04X}", static_cast<unsigned>(cp));
}

std::string quote(std::string_view text) {
  constexpr std::size_t kShown = 40;  // characters (UTF-8 lead bytes)
  std::string inner;
  std::size_t shown = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const unsigned char ch = static_cast<unsigned char>(text[i]);
    if ((ch & 0xC0) != 0x80 && shown++ == kShown) {
      inner += "...";
      break;
    }
    if (ch == '"' || ch == '\\') inner += '\\';
    inner += static_cast<char>(ch);
  }
  return "\"" + printable(inner) + "\"";
}

std::string closest_word(std::string_view word, std::span<const std::string_view> candidates) {
  if (word.size() > 64) return {};
  std::string best;
  std::size_t best_distance = 3;
  for (std::string_view c : candidates) {
    // Levenshtein distance, one row at a time.
    std::vector<std::size_t> row(c.size() + 1);
    for (std::size_t j = 0; j <= c.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= word.size(); ++i) {
      std::size_t diagonal = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= c.size(); ++j) {
        const std::size_t up = row[j];
        const char a = static_cast<char>(std::tolower(static_cast<unsigned char>(word[i - 1])));
        const char b = static_cast<char>(std::tolower(static_cast<unsigned char>(c[j - 1])));
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a == b ? 0 : 1)});
        diagonal = up;
      }
    }
    const std::size_t d = row[c.size()];
    if (d < best_distance && d < std::max<std::size_t>(c.size(), 2)) {
      best_distance = d;
      best = std::string(c);
    }
  }
  return best;
}

std::string shorten_path(const std::string& path) {
  constexpr std::size_t kHead = 3, kTail = 6, kSegment = 40;
  std::vector<std::string_view> segments;
  const std::string_view p(path);
  for (std::size_t i = 0; i < p.size();) {
    const std::size_t next = std::min(p.find('/', i + 1), p.size());
    segments.push_back(p.substr(i, next - i));  // with its leading '/'
    i = next;
  }
  std::string out;
  const auto add = [&](std::string_view seg) {
    if (seg.size() <= kSegment + 1) {
      out += seg;
      return;
    }
    std::size_t cut = kSegment + 1;
    while (cut > 1 && (static_cast<unsigned char>(seg[cut]) & 0xC0) == 0x80) --cut;  // not inside a character
    out += seg.substr(0, cut);
    out += "...";
  };
  if (segments.size() <= kHead + kTail + 1) {
    for (std::string_view seg : segments) add(seg);
    return out;
  }
  for (std::size_t i = 0; i < kHead; ++i) add(segments[i]);
  out += "/...";
  for (std::size_t i = segments.size() - kTail; i < segments.size(); ++i) add(segments[i]);
  return out;
}

}  // namespace qtrace::scene::detail
