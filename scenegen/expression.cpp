#include "expression.hpp"

#include <algorithm>
#include <cmath>

#include "cpu_reference.hpp"

namespace qtrace::scene {
namespace {

// How a scene node is seen from the world: its input point is linear * p + offset, and its value
// enters the expression as scale * value + bias.
struct Frame {
  glm::dmat3 linear{1.0};
  glm::dvec3 offset{0.0};
  bool translation = true;
  double scale = 1.0;
  double bias = 0.0;
};

// The frame of an operand that enters its node negated (a subtracted child, a complement's child):
// scale * (-v) + bias.
Frame negated(Frame f) {
  f.scale = -f.scale;
  return f;
}

// The frame of a transform's children.
Frame through(const Frame& f, const Node& n) {
  Frame c = f;
  const PointTransform& xf = n.xf;
  switch (xf.map) {
    case PointMap::Translate: c.offset = f.offset - xf.offset; break;
    case PointMap::Diagonal: {
      const glm::dmat3 d(xf.diagonal.x, 0.0, 0.0, 0.0, xf.diagonal.y, 0.0, 0.0, 0.0, xf.diagonal.z);
      c.linear = d * f.linear;
      c.offset = d * f.offset;
      c.translation = f.translation && xf.diagonal == glm::dvec3(1.0);
      break;
    }
    case PointMap::Linear:
      c.linear = xf.linear * f.linear;
      c.offset = xf.linear * f.offset + xf.offset;
      c.translation = false;
      break;
  }
  c.scale = f.scale * xf.distance_scale;
  return c;
}

class Builder {
 public:
  Builder(const Scene& s, Expression& e) : s_(s), e_(e) {}

  // Appends scene node i, seen through f, as the next operand of expression node parent (-1: root).
  void add(int i, const Frame& f, int parent) {
    const Node& n = s_.nodes[static_cast<std::size_t>(i)];
    const bool pos = f.scale > 0.0;
    const ExprOp lo = pos ? ExprOp::min : ExprOp::max, hi = pos ? ExprOp::max : ExprOp::min;
    const ExprOp slo = pos ? ExprOp::smin : ExprOp::smax, shi = pos ? ExprOp::smax : ExprOp::smin;
    switch (n.kind) {
      case NodeKind::sphere:
      case NodeKind::box:
      case NodeKind::cylinder:
      case NodeKind::cone:
      case NodeKind::torus:
      case NodeKind::plane: {
        ExprNode leaf;
        leaf.source = i;
        leaf.linear = f.linear;
        leaf.offset = f.offset;
        leaf.translation = f.translation;
        leaf.scale = f.scale;
        leaf.bias = f.bias;
        leaf.color = n.effective_color;
        append(std::move(leaf), parent);
        return;
      }
      case NodeKind::union_: return op(n, lo, 0.0, f, false, parent);
      case NodeKind::intersection: return op(n, hi, 0.0, f, false, parent);
      case NodeKind::difference: return op(n, hi, 0.0, f, true, parent);
      case NodeKind::smooth_union: return op(n, slo, std::abs(f.scale) * n.k, f, false, parent);
      case NodeKind::smooth_intersection: return op(n, shi, std::abs(f.scale) * n.k, f, false, parent);
      case NodeKind::smooth_difference: return op(n, shi, std::abs(f.scale) * n.k, f, true, parent);
      case NodeKind::offset: {
        Frame c = f;
        c.bias = f.bias - f.scale * n.r;
        return op(n, lo, 0.0, c, false, parent);
      }
      case NodeKind::complement: return op(n, hi, 0.0, negated(f), false, parent);  // -min = max of the negated
      case NodeKind::translate:
      case NodeKind::rotate:
      case NodeKind::scale:
      case NodeKind::matrix: {
        const Frame c = through(f, n);
        return op(n, c.scale > 0.0 ? ExprOp::min : ExprOp::max, 0.0, c, false, parent);
      }
    }
  }

 private:
  const Scene& s_;
  Expression& e_;

  int append(ExprNode node, int parent) {
    node.parent = parent;
    const int id = static_cast<int>(e_.nodes.size());
    e_.leaves += node.op == ExprOp::leaf;
    e_.nodes.push_back(std::move(node));
    if (parent >= 0) e_.nodes[static_cast<std::size_t>(parent)].children.push_back(id);
    return id;
  }

  // An operator over n's children, each seen through f (the subtracted ones of a difference negated).
  void op(const Node& n, ExprOp kind, double k, const Frame& f, bool subtract, int parent) {
    auto operand = [&](std::size_t j) { return subtract && j > 0 ? negated(f) : f; };
    if (n.children.size() == 1) return add(n.children.front(), operand(0), parent);
    const bool hard = kind == ExprOp::min || kind == ExprOp::max;
    int self = parent;
    if (!(hard && parent >= 0 && e_.nodes[static_cast<std::size_t>(parent)].op == kind)) {
      ExprNode node;
      node.op = kind;
      node.k = k;
      self = append(std::move(node), parent);
    }
    for (std::size_t j = 0; j < n.children.size(); ++j) add(n.children[j], operand(j), self);
  }
};

}  // namespace

Expression make_expression(const Scene& scene) {
  Expression e;
  e.nodes.reserve(scene.nodes.size());
  Builder(scene, e).add(0, Frame{}, -1);
  return e;
}

void leaf_values(const ExprNode& leaf, const Scene& scene, std::span<const glm::dvec3> points, double* out) {
  const Node& n = scene.nodes[static_cast<std::size_t>(leaf.source)];
  const auto axis = static_cast<int>(n.axis);
  // The primitive's formula is chosen once, then run at every point.
  const auto each = [&](auto formula) {
    for (std::size_t j = 0; j < points.size(); ++j) {
      const glm::dvec3 q = leaf.translation ? points[j] + leaf.offset : leaf.linear * points[j] + leaf.offset;
      const glm::dvec2 radial = axis == 0 ? glm::dvec2(q.y, q.z) : axis == 1 ? glm::dvec2(q.x, q.z) : glm::dvec2(q.x, q.y);
      out[j] = leaf.scale * formula(q, radial) + leaf.bias;
    }
  };
  using V2 = glm::dvec2;
  using V3 = glm::dvec3;
  switch (n.kind) {
    case NodeKind::sphere: return each([&](const V3& q, const V2&) { return cpu::sd_sphere(q, n.r); });
    case NodeKind::box: return each([&](const V3& q, const V2&) { return cpu::sd_box(q, n.half_size); });
    case NodeKind::cylinder:
      return each([&](const V3& q, const V2& r) { return cpu::sd_cylinder(r, q[axis], n.r, n.half_h); });
    case NodeKind::cone:
      return each([&](const V3& q, const V2& r) { return cpu::sd_cone(r, q[axis], n.r1, n.r2, n.half_h); });
    case NodeKind::torus: return each([&](const V3& q, const V2& r) { return cpu::sd_torus(r, q[axis], n.major, n.r); });
    case NodeKind::plane: return each([&](const V3& q, const V2&) { return cpu::sd_plane(q, n.normal, n.d); });
    default: return each([](const V3&, const V2&) { return 0.0; });
  }
}

double leaf_value(const ExprNode& leaf, const Scene& scene, const glm::dvec3& p) {
  double v = 0.0;
  leaf_values(leaf, scene, std::span<const glm::dvec3>(&p, 1), &v);
  return v;
}

double fold_step(ExprOp op, double acc, double v, double k) {
  switch (op) {
    case ExprOp::min: return std::min(acc, v);
    case ExprOp::max: return std::max(acc, v);
    case ExprOp::smin: return cpu::op_smin(acc, v, k);
    case ExprOp::smax: return cpu::op_smax(acc, v, k);
    case ExprOp::leaf: break;
  }
  return acc;
}

void Fold::add(double v, const glm::dvec3& color) {
  if (first_) {
    acc_ = selector_ = v;
    color_ = color;
    first_ = false;
    return;
  }
  acc_ = fold_step(op_.op, acc_, v, op_.k);
  const bool minimum = op_.op == ExprOp::min || op_.op == ExprOp::smin;
  if (minimum ? v < selector_ : v > selector_) {
    selector_ = v;
    color_ = color;
  }
}

double evaluate(const Expression& expr, const Scene& scene, const glm::dvec3& p, glm::dvec3* color) {
  thread_local std::vector<double> val;
  thread_local std::vector<glm::dvec3> col;
  val.resize(expr.nodes.size());
  col.resize(expr.nodes.size());
  for (std::size_t i = expr.nodes.size(); i-- > 0;) {
    const ExprNode& n = expr.nodes[i];
    if (n.op == ExprOp::leaf) {
      val[i] = leaf_value(n, scene, p);
      col[i] = n.color;
      continue;
    }
    Fold fold(n);
    for (int c : n.children) fold.add(val[static_cast<std::size_t>(c)], col[static_cast<std::size_t>(c)]);
    val[i] = fold.value();
    col[i] = fold.color();
  }
  if (color) *color = col[0];
  return val[0];
}

}  // namespace qtrace::scene
