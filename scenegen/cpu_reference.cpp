#include "cpu_reference.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace qtrace::scene {

namespace {

glm::dvec2 radial(const glm::dvec3& p, Axis a) {
  return a == Axis::X ? glm::dvec2(p.y, p.z) : a == Axis::Y ? glm::dvec2(p.x, p.z) : glm::dvec2(p.x, p.y);
}
double axial(const glm::dvec3& p, Axis a) { return p[static_cast<int>(a)]; }

glm::dvec3 map_point(const PointTransform& xf, const glm::dvec3& p) {
  switch (xf.map) {
    case PointMap::Translate: return p - xf.offset;
    case PointMap::Diagonal: return xf.uniform ? p * xf.diagonal.x : p * xf.diagonal;
    case PointMap::Linear: return xf.offset == glm::dvec3(0.0) ? xf.linear * p : xf.linear * p + xf.offset;
  }
  return p;
}

bool subtracts(NodeKind k) { return k == NodeKind::difference || k == NodeKind::smooth_difference; }

// Operand j of node n: the child's value, negated for the subtracted children of a difference.
double term(const Node& n, const std::vector<double>& val, std::size_t j) {
  const double v = val[n.children[j]];
  return subtracts(n.kind) && j > 0 ? -v : v;
}

template <typename F>
double fold(const Node& n, const std::vector<double>& val, F combine) {
  double acc = term(n, val, 0);
  for (std::size_t j = 1; j < n.children.size(); ++j) acc = combine(acc, term(n, val, j));
  return acc;
}

double min2(double a, double b) { return std::min(a, b); }
double max2(double a, double b) { return std::max(a, b); }

double node_value(const Node& n, const glm::dvec3& p, const std::vector<double>& val) {
  switch (n.kind) {
    case NodeKind::sphere: return cpu::sd_sphere(p, n.r);
    case NodeKind::box: return cpu::sd_box(p, n.half_size);
    case NodeKind::cylinder: return cpu::sd_cylinder(radial(p, n.axis), axial(p, n.axis), n.r, n.half_h);
    case NodeKind::cone: return cpu::sd_cone(radial(p, n.axis), axial(p, n.axis), n.r1, n.r2, n.half_h);
    case NodeKind::torus: return cpu::sd_torus(radial(p, n.axis), axial(p, n.axis), n.major, n.r);
    case NodeKind::plane: return cpu::sd_plane(p, n.normal, n.d);
    case NodeKind::union_: return fold(n, val, min2);
    case NodeKind::intersection:
    case NodeKind::difference: return fold(n, val, max2);
    case NodeKind::smooth_union: return fold(n, val, [&](double a, double b) { return cpu::op_smin(a, b, n.k); });
    case NodeKind::smooth_intersection:
    case NodeKind::smooth_difference: return fold(n, val, [&](double a, double b) { return cpu::op_smax(a, b, n.k); });
    case NodeKind::offset: {
      const double u = fold(n, val, min2);
      return n.r >= 0.0 ? u - n.r : u + (-n.r);
    }
    case NodeKind::complement: return -fold(n, val, min2);
    case NodeKind::translate:
    case NodeKind::rotate:
    case NodeKind::scale:
    case NodeKind::matrix: {
      const double u = fold(n, val, min2);
      return n.xf.distance_scale == 1.0 ? u : u * n.xf.distance_scale;
    }
  }
  return 0.0;
}

// The colour rule of glsl_emitter.cpp (leave_color).
glm::dvec3 node_color(const Node& n, const std::vector<double>& val, const std::vector<glm::dvec3>& col, double value) {
  if (n.uniform_color) return n.subtree_color;
  if (n.children.size() == 1) return col[n.children.front()];
  double selector = value;
  const bool hard = n.kind == NodeKind::union_ || n.kind == NodeKind::intersection || n.kind == NodeKind::difference;
  if (!hard) {
    const bool use_max = n.kind == NodeKind::smooth_intersection || n.kind == NodeKind::smooth_difference;
    selector = use_max ? fold(n, val, max2) : fold(n, val, min2);
  }
  for (std::size_t j = 0; j + 1 < n.children.size(); ++j) {
    if (selector == term(n, val, j)) return col[n.children[j]];
  }
  return col[n.children.back()];
}

}  // namespace

double sdf_and_color(const Scene& scene, const glm::dvec3& p, glm::dvec3* color_out) {
  // Per-thread scratch, so that evaluating millions of points does not allocate.
  thread_local std::vector<glm::dvec3> frame;
  thread_local std::vector<double> val;
  thread_local std::vector<glm::dvec3> col;
  const std::size_t count = scene.nodes.size();
  frame.resize(count);
  val.resize(count);
  if (color_out) col.resize(count);

  // Pre-order (parents first): the point each node's children see.
  for (std::size_t i = 0; i < count; ++i) {
    const Node& n = scene.nodes[i];
    const glm::dvec3& in = n.parent < 0 ? p : frame[n.parent];
    frame[i] = is_transform(n.kind) ? map_point(n.xf, in) : in;
  }
  // Reverse pre-order (children first): values and colours.
  for (std::size_t i = count; i-- > 0;) {
    const Node& n = scene.nodes[i];
    const glm::dvec3& in = n.parent < 0 ? p : frame[n.parent];
    val[i] = node_value(n, in, val);
    if (color_out) col[i] = node_color(n, val, col, val[i]);
  }
  if (color_out) *color_out = col[0];
  return val[0];
}

double sdf(const Scene& scene, const glm::dvec3& p) { return sdf_and_color(scene, p, nullptr); }

glm::dvec3 color(const Scene& scene, const glm::dvec3& p) {
  glm::dvec3 c(0.0);
  sdf_and_color(scene, p, &c);
  return c;
}

}  // namespace qtrace::scene
