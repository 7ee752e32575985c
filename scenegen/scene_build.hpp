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

// The float32 precision check (scene.hpp, kMinFeatureSteps): throws InputError at the primitive that
// cannot be represented, or adds one warning to scene.warnings. Needs the finished tree and the
// camera (the file's, or the default one), so readers call it last.
void check_precision(Scene& scene);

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

// ---- Numbers -------------------------------------------------------------------------------------
// The double of a decimal literal that a reader has already checked against its grammar
// ([-]digits[.digits][(e|E)[+|-]digits], digits possibly missing on one side of the '.'). Numbers
// are read as what they are or rejected, never silently changed: a literal too large for a double
// (it would be infinite), or one that is not zero but below the smallest normal double (it would
// read as 0 or as a subnormal that has lost its digits), is an InputError at loc.
double parse_decimal(std::string_view literal, const SourceLoc& loc, std::string_view path);

// A reader's position after the byte c of its text, for the SourceLoc of its messages: a '\n' starts
// the next line at column 1; every other byte but a UTF-8 continuation byte is one column, so that
// columns count characters (SourceLoc::col). The JSON and the .csg readers both advance through it.
inline void advance_position(char c, int& line, int& col) {
  if (c == '\n') {
    ++line;
    col = 1;
  } else if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) {
    ++col;
  }
}

// ---- Message helpers -----------------------------------------------------------------------------
// Text that did not come from qtrace (keys, strings, names and paths from a scene file, file names,
// tool output) made safe to print on a terminal, so that it cannot move the cursor, set a window
// title or fake a line of output. Escaped: C0 controls, DEL and C1 controls (U+0080..U+009F, which
// some terminals obey as ESC sequences) as \xNN or \uNNNN; bidirectional controls and line
// separators (U+061C, U+200E, U+200F, U+2028..U+202E, U+2066..U+2069) as \uNNNN; bytes that are not
// valid UTF-8 as \xNN. Everything else, including non-ASCII letters, is kept. The result is valid
// UTF-8 and printable(printable(x)) == printable(x), so format_error() can apply it to a whole
// message that already holds quoted text. The one escaping function of the project: every other
// helper here (quote) and format_error() go through it.
std::string printable(std::string_view text);
// The character at the start of `rest`, for "expected X, found Y" messages: "end of file", "end of
// line", "'c'" (printable ASCII), "character U+00E9" (anything else, controls included) or
// "byte 0xff (not UTF-8)".
std::string describe_character(std::string_view rest);
// "\"text\"" with quotes and backslashes escaped, printable() applied and text longer than 40
// characters shortened with "...", for naming a value from the file inside a one-line message.
std::string quote(std::string_view text);
// The candidate closest to word by edit distance when it is close (<= 2 edits), else "".
std::string closest_word(std::string_view word, std::span<const std::string_view> candidates);
// JSON-pointer-like paths can get long in deep trees or with long keys; keep messages to one
// readable line: at most 10 segments (the first 3 and the last 6 around "..."), each cut to 40
// characters.
std::string shorten_path(const std::string& path);

}  // namespace qtrace::scene::detail
