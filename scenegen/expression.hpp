#pragma once
// The scene's SDF as a world-space expression, the form that pruning and the GPU interpreter work
// on (docs/pruning.md). It is the scene tree with every unary node pushed into the leaves:
//
//   leaf      value = scale * sd_kind(linear * p + offset) + bias     (p a world point)
//   operator  min | max | smin_k | smax_k over its children, in order (a left fold)
//
// Transforms compose into the leaves' point maps and multiply their scale; offsets add to their
// bias; complements and the subtracted operands of differences negate them, which turns the
// operators above them into their duals (-min(a, b) = max(-a, -b), -smin_k = smax_k of the negated
// operands); smooth radii are expressed in world units (a smin_k b scaled by s > 0 is smin_(s k) of
// the scaled operands). Nested hard operators of the same kind are merged into one (min(a, min(b, c))
// = min(a, b, c)), and operators with one child disappear.
//
// The expression has the value of the scene tree everywhere, up to the rounding of the composed
// maps, and the same colours (the colour rule of glsl_emitter.cpp survives every rewrite above). Every
// node of it is 1-Lipschitz in world coordinates: each transform's distance scale cancels the norm
// of its point map.
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "scene.hpp"

namespace qtrace::scene {

enum class ExprOp : std::uint8_t { leaf, min, max, smin, smax };

struct ExprNode {
  ExprOp op = ExprOp::leaf;
  int parent = -1;
  std::vector<int> children;  // operators: the operands in fold order
  double k = 0.0;             // smin / smax: the blend radius in world units
  // Leaves:
  int source = -1;            // the scene node of the primitive (its kind and parameters)
  glm::dmat3 linear{1.0};     // world point -> the primitive's frame: q = linear * p + offset
  glm::dvec3 offset{0.0};
  bool translation = true;    // linear is the identity
  double scale = 1.0;         // value = scale * sd(q) + bias
  double bias = 0.0;
  glm::dvec3 color{0.0};      // the primitive's effective colour
};

struct Expression {
  std::vector<ExprNode> nodes;  // pre-order: nodes[0] is the root, a parent precedes its subtree
  int leaves = 0;
};

Expression make_expression(const Scene& scene);

// The expression's value (and colour) at world point p, in double precision.
double evaluate(const Expression& expr, const Scene& scene, const glm::dvec3& p, glm::dvec3* color = nullptr);

// The value of one leaf at p.
double leaf_value(const ExprNode& leaf, const Scene& scene, const glm::dvec3& p);
// Its values at several points at once (out[j] at points[j]), for the pruning build: the formula is
// chosen once for all of them.
void leaf_values(const ExprNode& leaf, const Scene& scene, std::span<const glm::dvec3> points, double* out);

// One step of an operator's left fold: acc <- op(acc, v) (op is not a leaf).
double fold_step(ExprOp op, double acc, double v, double k);

// Folds an operator's operands in order, with the colour rule of glsl_emitter.cpp: the colour is
// that of the first operand equal to the hard min (max, for max and smax) of the operands.
class Fold {
 public:
  explicit Fold(const ExprNode& op) : op_(op) {}
  void add(double v, const glm::dvec3& color);
  double value() const { return acc_; }
  const glm::dvec3& color() const { return color_; }

 private:
  const ExprNode& op_;
  bool first_ = true;
  double acc_ = 0.0, selector_ = 0.0;
  glm::dvec3 color_{0.0};
};

}  // namespace qtrace::scene
