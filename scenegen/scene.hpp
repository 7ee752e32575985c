#pragma once
// The qtrace scene: a CSG tree of signed-distance primitives, operators and transforms, read from
// the JSON scene format (version 1) or from OpenSCAD's exported .csg, with a conservative bounding
// box computed from the tree. The user-facing contract is docs/scene-format.md.
//
// Every reader error is an InputError whose what() is one line,
//   "scene.json:12:7: unknown node type \"torrus\"; did you mean \"torus\"? (at /root/children/2)",
// and readers never crash: nesting depth, primitive count, node count and file size are limited
// (constants below) and checked before any recursion or allocation that depends on them.
#include <cstddef>
#include <filesystem>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

namespace qtrace::scene {

// ---- Limits (documented in docs/scene-format.md) ------------------------------------------------
inline constexpr int kFormatVersion = 1;
inline constexpr int kMaxDepth = 256;          // nodes on any root-to-leaf path (the root is depth 1)
inline constexpr int kMaxPrimitives = 32768;   // primitives in one scene (above 4096 the scene is not inlined as GLSL)
inline constexpr int kMaxNodes = 131072;       // nodes of all kinds in one scene
inline constexpr double kMaxMagnitude = 1e9;   // every number in a scene file: finite, |x| <= this
inline constexpr std::size_t kMaxFileBytes = std::size_t{64} << 20;  // 64 MiB
// Values in one file, counted while parsing so that a huge but shallow file stops early instead of
// building a tree first: JSON values, or .csg statements, arguments and values. 32 per node is
// more than any valid scene at the node limit needs (a matrix node with a colour is 28 values).
inline constexpr int kMaxValues = 32 * kMaxNodes;
// Elements of one JSON array or .csg vector: the longest a valid scene needs is a "children"
// array, and every child holds at least one primitive, so the primitive limit bounds it.
inline constexpr int kMaxArrayElements = 2 * kMaxPrimitives;
// Transforms compose: the map from a node's frame to the scene's frame (the product of the
// transforms from the root down to it) must scale by factors (its singular values) within
// [kMinComposedScale, kMaxComposedScale] and stretch no direction more than kMaxComposedStretch
// times another (a single matrix has the same stretch limit). float32 has about 7 significant
// digits: beyond this range a subtree's own unit is lost next to the scene's, and the inverse maps
// emitted for the GPU would leave float32's normal range.
inline constexpr double kMinComposedScale = 1e-6;
inline constexpr double kMaxComposedScale = 1e6;
inline constexpr double kMaxComposedStretch = 1e6;
// float32 precision where the scene is (scenegen/precision.cpp): a bounded primitive's smallest
// dimension in the scene's frame, in float32 steps (the spacing of float32 numbers at the largest
// coordinate of its box), must be at least kMinFeatureSteps, else the file is rejected at the
// primitive: the shape cannot be represented there. Below kWarnFeatureSteps, with the camera's eye
// counted as well, the scene gets one warning: at 1024 steps a feature 256 pixels wide has a
// half-pixel tolerance of 2 float32 steps, and renders lose precision (docs/scene-format.md).
inline constexpr double kMinFeatureSteps = 16;
inline constexpr double kWarnFeatureSteps = 1024;
// JSON nesting (arrays and objects) allowed by the reader: a node costs two levels (the object
// and its "children" array), plus a few for the top level.
inline constexpr int kMaxJsonNesting = 2 * kMaxDepth + 8;

// ---- Errors --------------------------------------------------------------------------------------
struct SourceLoc {
  std::string file;
  int line = 0;  // 1-based; 0 = unknown
  int col = 0;   // 1-based, in characters (UTF-8 code points)
};

// A bad scene file. what() is the complete one-line message "file:line:col: message (at /path)".
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "file:line:col: message (at path)"; the " (at ...)" part only when path is not empty.
std::string format_error(const SourceLoc& loc, std::string_view message, std::string_view path = {});
[[noreturn]] void throw_input_error(const SourceLoc& loc, std::string_view message, std::string_view path = {});

// ---- Geometry helpers ----------------------------------------------------------------------------
struct Camera {
  glm::dvec3 eye{0.0}, target{0.0}, up{0.0, 1.0, 0.0};
  double fov_y_deg = 45.0;
};

// Axis-aligned box. Sides may be infinite (a half-space, a complement). Default: empty.
struct Aabb {
  glm::dvec3 lo{std::numeric_limits<double>::infinity()};
  glm::dvec3 hi{-std::numeric_limits<double>::infinity()};

  glm::dvec3 size() const;      // hi - lo (0 for an empty box)
  double diagonal() const;      // |hi - lo| (0 for an empty box)
  glm::dvec3 center() const;
  bool empty() const;           // lo > hi on some axis
  bool finite() const;          // not empty and every side finite
  bool contains(const glm::dvec3& p, double slack = 0.0) const;
  bool contains(const Aabb& other, double slack = 0.0) const;
  static Aabb everything();     // (-inf, +inf)^3
};

// ---- Node kinds (scenegen/node_kinds.def) -------------------------------------------------------
enum class NodeKind {
#define QT_NODE(id, keyword, category, distance, glsl_file, fields) id,
#include "node_kinds.def"
#undef QT_NODE
};
enum class NodeCategory { Primitive, Operator, Transform };
enum class DistanceTag { Exact, Bound, Keeps };

struct NodeKindInfo {
  NodeKind kind;
  std::string_view keyword;     // the JSON "type"
  NodeCategory category;
  DistanceTag distance;
  std::string_view glsl_file;   // glsl/ library file ("" = inline code in scene.glsl)
  std::string_view fields;      // JSON fields besides "type" and "color"; '*' marks required ones
};
std::span<const NodeKindInfo> node_kinds();
const NodeKindInfo& kind_info(NodeKind kind);
std::string_view keyword(NodeKind kind);
std::optional<NodeKind> kind_from_keyword(std::string_view keyword);
inline bool is_primitive(NodeKind k) { return kind_info(k).category == NodeCategory::Primitive; }
inline bool is_transform(NodeKind k) { return kind_info(k).category == NodeCategory::Transform; }

enum class Axis { X = 0, Y = 1, Z = 2 };

// How a transform node maps its parent's point into its children's frame (the inverse of the
// node's transform, computed on the host in double precision):
//   Translate: p' = p - offset       Diagonal: p' = p * diagonal (component-wise)
//   Linear:    p' = linear * p + offset
// and the children's distance is multiplied by distance_scale (1 for rigid motions; s for a
// uniform scale; the smallest singular value of the forward matrix otherwise).
enum class PointMap { Translate, Diagonal, Linear };
struct PointTransform {
  PointMap map = PointMap::Translate;
  glm::dmat3 linear{1.0};
  glm::dvec3 diagonal{1.0};
  glm::dvec3 offset{0.0};
  bool uniform = false;         // Diagonal with equal components
  double distance_scale = 1.0;
  // The forward map as written in the file (p_parent = forward_linear * p + forward_offset).
  glm::dmat3 forward_linear{1.0};
  glm::dvec3 forward_offset{0.0};
};

// One node of the tree. Which parameters are meaningful depends on kind (see each field).
struct Node {
  NodeKind kind = NodeKind::union_;
  SourceLoc loc;                // where the node starts in its file
  std::string where;            // its JSON path ("/root/children/2") or .csg node path

  std::vector<int> children;    // indices into Scene::nodes, in file order
  int parent = -1;
  int depth = 1;                // the root is depth 1
  std::string id;               // node path for generated names: "0", "0_2", "0_2_1", ...

  double r = 0.0;               // sphere, cylinder radius; torus minor radius; offset amount
  double r1 = 0.0, r2 = 0.0;    // cone radii at -h/2 and +h/2
  double major = 0.0;           // torus major radius R
  double half_h = 0.0;          // cylinder, cone: half of the full height h
  glm::dvec3 half_size{0.0};    // box: half of "size"
  glm::dvec3 normal{0.0};       // plane: unit normal; inside is dot(normal, p) <= d
  double d = 0.0;               // plane offset along the unit normal
  Axis axis = Axis::Z;          // cylinder, cone, torus
  double k = 0.0;               // smooth operators: blend radius
  PointTransform xf;            // transforms

  std::optional<glm::dvec3> color;  // as written on this node
  glm::dvec3 effective_color{0.0};  // inherited (innermost colour wins; default_color() at the top)
  bool uniform_color = true;        // every primitive below has the same effective colour,
  glm::dvec3 subtree_color{0.0};    //   namely this one
  Aabb bounds;                      // conservative box of this node's solid, in its parent's frame
  double bounds_slack = 1.0;        // c in (0, 1]: f(x) >= c * dist(x, bounds) outside bounds
};

struct Scene {
  std::string name, description, source_file;
  std::optional<Camera> camera;     // absent in .csg files
  std::vector<Node> nodes;          // pre-order: nodes[0] is the root, a parent precedes its subtree
  Aabb bounds;                      // conservative AABB of the solid, computed from the tree
  int primitive_count = 0;
  int operator_count = 0;           // operators and transforms
  int max_depth = 0;
  glm::dvec3 world_up{0.0, 1.0, 0.0};  // the file format's up: +y for JSON, +z for OpenSCAD
  // Problems that do not stop the render, each one line "file:line:col: warning: ... (at /path)"
  // (at most one today: float32 precision, kWarnFeatureSteps). load_scene prints them to stderr.
  std::vector<std::string> warnings;

  const Node& root() const { return nodes.front(); }
};

glm::dvec3 default_color();         // (0.75, 0.75, 0.75)

// The distance between adjacent float32 numbers at |x| = magnitude: 2^(e-24) for magnitude in
// [2^(e-1), 2^e), e.g. 64 at 1e9 and 2^-23 at 1.
double float32_spacing(double magnitude);

// The float32 precision warning of scene.warnings (kWarnFeatureSteps) for a camera at `eye`
// instead of the scene's own: for a camera given on the command line. None when the view is fine.
std::optional<std::string> precision_warning(const Scene& scene, const glm::dvec3& eye);

// ---- Reading ---------------------------------------------------------------------------------------
// By extension: .json, .csg, or .scad (converted by running `openscad -o tmp.csg file.scad` when
// openscad is on PATH; otherwise an InputError says so). An unreadable file is an InputError
// naming the file and the reason. The scene's warnings are printed to stderr, one line each
// prefixed "qtrace: ", so that every command shows them; the parse_* functions only collect them.
Scene load_scene(const std::filesystem::path& file);
Scene parse_json_scene(std::string_view text, const std::string& file_name);
Scene parse_csg_scene(std::string_view text, const std::string& file_name);

// ---- Cameras -------------------------------------------------------------------------------------
// Frames the box: the target is the box centre; the eye looks down at 30 degrees of elevation and
// 45 degrees of azimuth (y up: from +x +y +z; z up: from +x -y +z), at the distance where the box's
// bounding sphere fits the vertical field of view with a 10 % margin:
//   distance = 1.1 * (diagonal / 2) / sin(fov_y / 2).
Camera default_camera(const Aabb& bounds, double fov_y_deg = 45.0);
Camera default_camera(const Aabb& bounds, double fov_y_deg, const glm::dvec3& up);
// The scene's camera, or default_camera(bounds, 45, world_up).
Camera camera_or_default(const Scene& scene);

}  // namespace qtrace::scene
