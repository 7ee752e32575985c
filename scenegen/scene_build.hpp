#pragma once
// Internal to scenegen: what the JSON and the .csg readers share. Both build a DraftNode tree
// (nested, in file order) and hand it to finalize(), which flattens it into Scene::nodes and
// computes everything derived from the tree (ids, colours, bounds, counts).
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "scene.hpp"

namespace qtrace::scene::detail {

struct DraftNode {
  Node node;  // kind, loc, where, parameters and colour; children/ids/bounds are set by finalize()
  std::vector<DraftNode> children;
};

// Counts nodes while a reader builds its tree, so that the primitive and node limits fail at the
// first node over the limit, before more memory is spent.
class NodeCounter {
 public:
  void add(const Node& node);  // throws InputError at node.loc when a limit is exceeded
  int primitives() const { return primitives_; }

 private:
  int primitives_ = 0;
  int nodes_ = 0;
};

// Flattens `root` into scene.nodes (pre-order), assigns ids ("0", "0_1", ...), inherits colours,
// computes the conservative bounds of every node and of the scene, and fills the counts. Throws
// InputError when the tree is too deep or the root solid is unbounded.
void finalize(DraftNode&& root, Scene& scene);

// ---- Transforms (host side, double precision) ----------------------------------------------------
// Each returns the PointTransform of a node whose forward map is p_parent = A * p_child + t.
PointTransform make_translate(const glm::dvec3& v);
PointTransform make_rotate(const glm::dvec3& unit_axis, double degrees);
PointTransform make_scale(const glm::dvec3& s);  // every s > 0
// A general affine map; a pure translation becomes Translate. Throws InputError (at loc, where)
// when A is singular or too badly conditioned (sigma_max / sigma_min > 1e6).
PointTransform make_affine(const glm::dmat3& a, const glm::dvec3& t, const SourceLoc& loc,
                           const std::string& where);
// The forward rotation matrix (right-handed, degrees); exact at multiples of 90 degrees.
glm::dmat3 rotation_matrix(const glm::dvec3& unit_axis, double degrees);
// Singular values of a 3x3 matrix in ascending order (Jacobi eigenvalues of A^T A).
glm::dvec3 singular_values(const glm::dmat3& a);
// The box of {A p + t : p in box}; infinite sides stay infinite (0 * inf never occurs).
Aabb transform_box(const Aabb& box, const glm::dmat3& a, const glm::dvec3& t);

// ---- Message helpers -----------------------------------------------------------------------------
// "\"text\"" with control characters escaped and long text shortened, safe for one-line messages.
std::string quote(std::string_view text);
// The candidate closest to word by edit distance when it is close (<= 2 edits), else "".
std::string closest_word(std::string_view word, std::span<const std::string_view> candidates);
// JSON-pointer-like paths can get long in deep trees; keep messages to one readable line.
std::string shorten_path(const std::string& path);

}  // namespace qtrace::scene::detail
