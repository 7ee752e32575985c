// Per-region pruning on the CPU (no GPU): the world-space expression equals the scene tree, every
// cell's pruned tree equals the full one inside the cell (value and colour), the rules hold for each
// operator, and the GPU tapes encode exactly the pruned trees (decoded here by a CPU interpreter
// written from glsl/prune/tape_interface.h, independent of glsl/prune/tape.glsl).
#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "glsl/prune/tape_interface.h"
#include "scenegen/cpu_reference.hpp"
#include "scenegen/expression.hpp"
#include "scenegen/prune.hpp"
#include "scenegen/scene.hpp"
#include "scenegen/tape.hpp"
#include "test_util.hpp"

namespace qtrace::scenegen_test {
namespace {

// Points uniformly in the scene's box grown by 25 % of its size on every side.
std::vector<glm::dvec3> random_points(const scene::Scene& sc, int count, std::uint64_t seed) {
  const glm::dvec3 size = sc.bounds.size();
  const glm::dvec3 lo = sc.bounds.lo - 0.25 * size, hi = sc.bounds.hi + 0.25 * size;
  std::mt19937_64 rng(seed);
  std::vector<glm::dvec3> out(static_cast<std::size_t>(count));
  for (auto& p : out)
    for (int a = 0; a < 3; ++a) p[a] = std::uniform_real_distribution<double>(lo[a], hi[a])(rng);
  return out;
}

TEST(Prune, ExpressionEqualsTheSceneTree) {
  for (const auto& path : shipped_scenes()) {
    SCOPED_TRACE(path.string());
    const scene::Scene sc = scene::load_scene(path);
    const scene::Expression e = scene::make_expression(sc);
    EXPECT_EQ(e.leaves, sc.primitive_count);
    const double tol = 1e-9 * sc.bounds.diagonal();
    int bad_value = 0, bad_color = 0;
    for (const auto& p : random_points(sc, 20'000, 7)) {
      glm::dvec3 c_expr, c_tree;
      const double v = scene::evaluate(e, sc, p, &c_expr);
      const double want = scene::sdf_and_color(sc, p, &c_tree);
      bad_value += !(std::abs(v - want) <= tol);
      bad_color += c_expr != c_tree;
    }
    EXPECT_EQ(bad_value, 0);
    EXPECT_EQ(bad_color, 0);
  }
}

// The acceptance check: 100 000 random points per shipped scene in the box grown by 25 %, the
// pruned tree of the containing cell against the full tree, within 1e-9 of the scene size (the
// difference is the rounding of composed transforms; measured: at most 1.3e-15 of the size).
TEST(Prune, PrunedTreeEqualsTheFullTreeInEveryCell) {
  for (const auto& path : shipped_scenes()) {
    SCOPED_TRACE(path.string());
    const scene::Scene sc = scene::load_scene(path);
    // A coarse grid, and the default of render, bench and view (--prune-res auto: 64 cells, 128 near
    // the surface for a crowded scene; paper model 7 gets 128).
    for (int res : {8, 64}) {
      scene::PruneSettings settings;
      settings.resolution = res;
      if (res == 64) settings = scene::auto_prune_settings();
      const scene::PrunedScene pruned(sc, settings);
      const double tol = 1e-9 * sc.bounds.diagonal();
      int bad_value = 0, bad_color = 0, in_grid = 0;
      double worst = 0;
      for (const auto& p : random_points(sc, res == 64 ? 100'000 : 20'000, 11)) {
        glm::dvec3 c_pruned, c_tree;
        const double v = pruned.sdf_and_color(p, &c_pruned);
        const double want = scene::sdf_and_color(sc, p, &c_tree);
        worst = std::max(worst, std::abs(v - want));
        bad_value += !(std::abs(v - want) <= tol);
        bad_color += c_pruned != c_tree;
        in_grid += pruned.grid().cell_of(p) >= 0;
      }
      EXPECT_EQ(bad_value, 0) << "worst difference " << worst;
      EXPECT_EQ(bad_color, 0);
      EXPECT_GT(in_grid, 0);
      // Pruning pays: a cell keeps fewer leaves than the scene has (for scenes of several parts).
      if (sc.primitive_count >= 8) {
        EXPECT_LT(pruned.stats().mean_primitives, 0.75 * sc.primitive_count);
      }
    }
  }
}

// Far cells (PruneSettings::far_sides): a finest cell far from the surface keeps its parent's tree, a
// superset of the tree that pruning it would give, and every cell near the surface gets exactly the
// tree that pruning every cell gives. Model 7 at 128 cells is what --prune-res auto builds for it.
TEST(Prune, FarCellsKeepACoarserTreeAndCellsNearTheSurfaceTheirOwn) {
  for (const auto& [name, res] : {std::pair{"model5.json", 64}, std::pair{"model7.json", 128}}) {
    SCOPED_TRACE(name);
    const scene::Scene sc = scene::load_scene(source_dir() / "scenes/paper" / name);
    scene::PruneSettings all;
    all.resolution = res;
    all.far_sides = -1.0;
    scene::PruneSettings cut = all;
    cut.far_sides = 1.0;
    const scene::PrunedScene full(sc, all), far(sc, cut);
    const scene::PruneGrid& g = far.grid();
    ASSERT_EQ(g.cells(), full.grid().cells());
    const double near = 2.0 * 0.5 * std::sqrt(3.0) * g.cell;
    int coarser = 0, near_cells = 0;
    for (int c = 0; c < g.cells(); ++c) {
      const std::span<const int> a = far.tree(far.tree_of_cell(c)), b = full.tree(full.tree_of_cell(c));
      // Both are subsequences of the full expression in pre-order; b must be one of a.
      ASSERT_TRUE(std::includes(a.begin(), a.end(), b.begin(), b.end()) || std::ranges::equal(a, b)) << "cell " << c;
      const glm::dvec3 centre = g.lo + (glm::dvec3(g.coords(c)) + 0.5) * g.cell;
      if (std::abs(scene::sdf(sc, centre)) < 0.999 * near) {
        ++near_cells;
        ASSERT_TRUE(std::ranges::equal(a, b)) << "near cell " << c;
      }
      coarser += !std::ranges::equal(a, b);
    }
    EXPECT_GT(near_cells, 0);
    EXPECT_GT(coarser, g.cells() / 10);  // the cut happens
    EXPECT_EQ(far.stats().mean_primitives_near, full.stats().mean_primitives_near);
    EXPECT_GT(far.stats().mean_primitives, full.stats().mean_primitives);
  }
}

// --prune-res auto: a grid of 64 cells, built again at 128 where the cells near the surface keep more
// than 4 primitives on average (paper model 7, 660 primitives: about 5), not where they keep fewer
// (model 5, 69 primitives: about 2), nor where the finer grid would hold too many cells.
TEST(Prune, OnlyACrowdedSceneGetsTheFinerGrid) {
  const scene::PruneSettings autos = scene::auto_prune_settings();
  const scene::Scene crowded = scene::load_scene(source_dir() / "scenes/paper/model7.json");
  const scene::PrunedScene fine(crowded, autos);
  EXPECT_EQ(std::max({fine.grid().res.x, fine.grid().res.y, fine.grid().res.z}), 128);
  EXPECT_EQ(fine.stats().crowded_from, 64);
  EXPECT_GT(fine.stats().crowded_near, 4.0);
  EXPECT_LE(fine.stats().mean_primitives_near, 4.0);
  // Not when the finer grid would hold more cells than crowded_max_cells (model 7's holds 475 136).
  scene::PruneSettings capped = autos;
  capped.crowded_max_cells = 400'000;
  const scene::PrunedScene kept(crowded, capped);
  EXPECT_EQ(std::max({kept.grid().res.x, kept.grid().res.y, kept.grid().res.z}), 64);
  EXPECT_EQ(kept.stats().crowded_from, 0);
  EXPECT_GT(kept.stats().mean_primitives_near, 4.0);
  const scene::Scene sparse = scene::load_scene(source_dir() / "scenes/paper/model5.json");
  const scene::PrunedScene coarse(sparse, autos);
  EXPECT_EQ(std::max({coarse.grid().res.x, coarse.grid().res.y, coarse.grid().res.z}), 64);
  EXPECT_EQ(coarse.stats().crowded_from, 0);
  EXPECT_LE(coarse.stats().mean_primitives_near, 4.0);
}

// Every kept operator keeps at least one operand, so no subtree whose leaves are all dropped is
// ever evaluated, and the coarse-to-fine build never keeps what the parent region dropped.
TEST(Prune, KeptOperatorsKeepAnOperandAndFineCellsKeepLess) {
  const scene::Scene sc = scene::load_scene(source_dir() / "scenes/paper/model7.json");
  const scene::PrunedScene pruned(sc, {32, 0.125});
  const scene::Expression& e = pruned.expression();
  std::vector<std::uint8_t> kept(e.nodes.size());
  for (int t = 0; t < pruned.trees(); ++t) {
    std::fill(kept.begin(), kept.end(), 0);
    for (int i : pruned.tree(t)) kept[static_cast<std::size_t>(i)] = 1;
    for (int i : pruned.tree(t)) {
      const auto& n = e.nodes[static_cast<std::size_t>(i)];
      if (n.parent >= 0) {
        ASSERT_TRUE(kept[static_cast<std::size_t>(n.parent)]) << "a kept node under a dropped one";
      }
      if (n.op == scene::ExprOp::leaf) continue;
      int children = 0;
      for (int c : n.children) children += kept[static_cast<std::size_t>(c)];
      ASSERT_GE(children, 1);
    }
  }
  EXPECT_EQ(pruned.primitives(0), 660);  // tree 0 is the full expression
  EXPECT_LT(pruned.stats().mean_primitives, 20);
}

// The rules for smooth operators: an operand k or more above the running smooth minimum cannot
// change it, and one closer than k must stay (it blends).
TEST(Prune, SmoothUnionKeepsOperandsWithinTheBlendRadius) {
  auto scene_with_gap = [](double gap) {
    return scene::parse_json_scene(R"({"qtrace_scene":1,"root":{"type":"smooth_union","k":0.5,"children":[
      {"type":"sphere","r":1},
      {"type":"translate","v":[)" + std::to_string(2.0 + gap) + R"(,0,0],"children":[{"type":"sphere","r":1}]}]}})",
                                   "smooth.json");
  };
  for (double gap : {0.05, 0.4, 1.5}) {
    SCOPED_TRACE(gap);
    const scene::Scene sc = scene_with_gap(gap);
    const scene::PrunedScene pruned(sc, {32, 0.125});
    int bad = 0;
    for (const auto& p : random_points(sc, 20'000, 3))
      bad += !(std::abs(pruned.sdf(p) - scene::sdf(sc, p)) <= 1e-12 * sc.bounds.diagonal());
    EXPECT_EQ(bad, 0);
    // Between the spheres, where their distances differ by less than k, both are kept.
    const int mid = pruned.grid().cell_of({1.0 + 0.5 * gap, 0.0, 0.0});
    ASSERT_GE(mid, 0);
    EXPECT_EQ(pruned.primitives(pruned.tree_of_cell(mid)), 2);
    // Far to the left only the first sphere is needed.
    const int left = pruned.grid().cell_of({sc.bounds.lo.x, 0.0, 0.0});
    ASSERT_GE(left, 0);
    EXPECT_EQ(pruned.primitives(pruned.tree_of_cell(left)), 1);
  }
}

// ---- The tapes, decoded on the CPU -----------------------------------------------------------------

float f32(std::uint32_t bits) { return std::bit_cast<float>(bits); }

// Runs cell entry `entry` of `tape` at p in float32, from the layout of tape_interface.h.
float run_tape(const scene::Tape& tape, int entry, const glm::vec3& p, glm::vec3* color) {
  const auto& L = tape.layout;
  const std::uint32_t* cell = &tape.cells[static_cast<std::size_t>(entry) * 4];
  std::vector<float> stack, sel;
  std::vector<glm::vec3> col;
  for (std::uint32_t i = 0; i < cell[1]; ++i) {
    const std::uint32_t* t = &tape.texels[(static_cast<std::size_t>(cell[0]) + i * static_cast<std::size_t>(L.stride)) * 4];
    const glm::vec3 leaf_color = L.color_texel >= 0 ? glm::vec3(f32(t[4 * L.color_texel]), f32(t[4 * L.color_texel + 1]),
                                                                f32(t[4 * L.color_texel + 2]))
                                                    : glm::vec3(0.0f);
    if (L.spheres) {
      // One texel: offset, radius less the bias; the scene is one min (the colour: the first minimum's).
      const glm::vec3 q = p + glm::vec3(f32(t[0]), f32(t[1]), f32(t[2]));
      const float v = float(scene::cpu::sd_sphere(glm::dvec3(q), f32(t[3])));
      if (stack.empty() || v < stack.back()) {
        stack.assign(1, v);
        col.assign(1, leaf_color);
      }
      continue;
    }
    const std::uint32_t ctrl = t[0];
    const std::uint32_t kind = ctrl & QT_TAPE_KIND_MASK;
    if (kind != 0) {
      glm::vec3 q(f32(t[1]), f32(t[2]), f32(t[3]));
      if (L.linear_texel >= 0) {
        const std::uint32_t* m = t + 4 * L.linear_texel;
        q += glm::vec3(glm::dot(glm::vec3(f32(m[0]), f32(m[1]), f32(m[2])), p),
                       glm::dot(glm::vec3(f32(m[4]), f32(m[5]), f32(m[6])), p),
                       glm::dot(glm::vec3(f32(m[8]), f32(m[9]), f32(m[10])), p));
      } else {
        q += p;
      }
      // As prune/tape.glsl: the scene's one axis where it has one (TapeLayout::axis), else the leaf's.
      const int axis = L.axis >= 0 ? L.axis : int((ctrl >> QT_TAPE_AXIS_SHIFT) & 3u);
      const glm::dvec3 qd(q);
      const glm::dvec2 radial = axis == 0 ? glm::dvec2(qd.y, qd.z) : axis == 1 ? glm::dvec2(qd.x, qd.z) : glm::dvec2(qd.x, qd.y);
      const double prm[3] = {f32(t[4]), f32(t[5]), f32(t[6])};
      double d = 0;
      switch (L.kinds[kind - 1]) {
        case scene::NodeKind::sphere: d = scene::cpu::sd_sphere(qd, prm[0]); break;
        case scene::NodeKind::box: {  // with cylinders, it shares their formula and reads q in its axis's frame
          const bool shared = std::find(L.kinds.begin(), L.kinds.end(), scene::NodeKind::cylinder) != L.kinds.end();
          const glm::dvec3 qa = !shared ? qd : axis == 0 ? glm::dvec3(qd.y, qd.z, qd.x) : axis == 1 ? glm::dvec3(qd.x, qd.z, qd.y) : qd;
          d = scene::cpu::sd_box(qa, {prm[0], prm[1], prm[2]});
          break;
        }
        case scene::NodeKind::cylinder: d = scene::cpu::sd_cylinder(radial, qd[axis], prm[0], prm[2]); break;
        case scene::NodeKind::cone: d = scene::cpu::sd_cone(radial, qd[axis], prm[0], prm[1], prm[2]); break;
        case scene::NodeKind::torus: d = scene::cpu::sd_torus(radial, qd[axis], prm[0], prm[1]); break;
        case scene::NodeKind::plane: d = scene::cpu::sd_plane(qd, {prm[0], prm[1], prm[2]}, 0.0); break;
        default: ADD_FAILURE() << "not a leaf kind";
      }
      const double scale = L.texel2 ? f32(t[8]) : ((ctrl >> QT_TAPE_NEGATE_BIT) & 1u) ? -1.0 : 1.0;
      const float v = float(scale * d + f32(t[7]));
      stack.push_back(v);
      sel.push_back(v);
      col.push_back(leaf_color);
    }
    const std::uint32_t merges = (ctrl >> QT_TAPE_MERGES_SHIFT) & 7u;
    for (std::uint32_t j = 0; j < merges; ++j) {
      const std::uint32_t op = (ctrl >> (QT_TAPE_OPS + 2 * j)) & 3u;
      // Radii are stored only where a smooth merge needs one (texel 2, then the k texel).
      const bool smooth = op == QT_TAPE_OP_SMIN || op == QT_TAPE_OP_SMAX;
      if (smooth && !(j < 2 ? L.texel2 : L.k_texel >= 0)) {
        ADD_FAILURE() << "a smooth merge without a stored radius";
        return 0.0f;
      }
      const float k = !smooth ? 0.0f : j < 2 ? f32(t[10 + j]) : f32(t[4 * L.k_texel + (j - 2)]);
      const float b = stack.back(), a = stack[stack.size() - 2];
      float r = op == QT_TAPE_OP_MAX ? std::max(a, b) : std::min(a, b);
      if (op == QT_TAPE_OP_SMIN) r = float(scene::cpu::op_smin(a, b, k));
      if (op == QT_TAPE_OP_SMAX) r = float(scene::cpu::op_smax(a, b, k));
      const bool minimum = op == QT_TAPE_OP_MIN || op == QT_TAPE_OP_SMIN;
      const float sa = sel[sel.size() - 2];
      const bool take = minimum ? b < sa : b > sa;
      const glm::vec3 c = take ? col.back() : col[col.size() - 2];
      stack.pop_back(), sel.pop_back(), col.pop_back();
      stack.back() = r, sel.back() = take ? b : sa, col.back() = c;
    }
    if ((ctrl >> QT_TAPE_RESET_BIT) & 1u) sel.back() = stack.back();
    EXPECT_LE(int(stack.size()), L.stack);
  }
  EXPECT_EQ(stack.size(), 1u);
  if (color) *color = col.empty() ? glm::vec3(0.0f) : col.back();
  return stack.empty() ? 0.0f : stack.back();
}

TEST(Prune, TapesEncodeThePrunedTrees) {
  for (const auto& path : shipped_scenes()) {
    SCOPED_TRACE(path.string());
    const scene::Scene sc = scene::load_scene(path);
    const scene::PrunedScene pruned(sc, {32, 0.125});
    for (bool unpruned : {false, true}) {
      const scene::Tape tape = scene::make_tape(pruned, unpruned);
      ASSERT_EQ(tape.cells.size(), 4u * (static_cast<std::size_t>(pruned.grid().cells()) + 1));
      const double tol = 2e-5 * sc.bounds.diagonal();  // float32 against double
      int bad_value = 0, bad_color = 0;
      for (const auto& p : random_points(sc, 4'000, 5)) {
        const int cell = pruned.grid().cell_of(p);
        const int entry = unpruned || cell < 0 ? pruned.grid().cells() : cell;
        glm::vec3 c(0.0f);
        const float v = run_tape(tape, entry, glm::vec3(p), &c);
        glm::dvec3 want_color;
        const double want = pruned.sdf_and_color(glm::dvec3(glm::vec3(p)), &want_color);
        bad_value += !(std::abs(v - want) <= tol);
        if (tape.layout.color_texel >= 0) bad_color += glm::distance(glm::dvec3(c), want_color) > 1e-6;
      }
      EXPECT_EQ(bad_value, 0);
      EXPECT_EQ(bad_color, 0);
      // Only what the scene uses reaches the shader.
      for (const auto& info : scene::node_kinds()) {
        if (!scene::is_primitive(info.kind)) continue;
        bool used = false;
        for (const auto& n : sc.nodes) used = used || n.kind == info.kind;
        EXPECT_EQ(tape.glsl.find(std::string(info.glsl_file)) != std::string::npos, used) << info.keyword;
      }
    }
  }
}

// The tape layout of a scene whose root is `json`, on an 8-cell grid.
scene::TapeLayout layout(const std::string& json) {
  const scene::Scene sc = scene::parse_json_scene(R"({"qtrace_scene":1,"root":)" + json + "}", "layout.json");
  return scene::make_tape(scene::PrunedScene(sc, {8, 0.125})).layout;
}

// A union of translated spheres packs each leaf into one texel; anything else keeps the general
// layout (a scaled, rotated or non-sphere leaf, or an operator other than one min).
TEST(Prune, OnlyAUnionOfPlainSpheresUsesTheOneTexelLayout) {
  const std::string a = R"({"type":"sphere","r":1})";
  const std::string b = R"({"type":"translate","v":[2.5,0,0],"children":[{"type":"sphere","r":0.5}]})";
  const scene::TapeLayout spheres = layout(R"({"type":"union","children":[)" + a + "," + b + "]}");
  EXPECT_TRUE(spheres.spheres);
  EXPECT_EQ(spheres.stride, 1);
  EXPECT_TRUE(layout(a).spheres);
  EXPECT_TRUE(layout(R"({"type":"offset","r":0.1,"children":[)" + a + "]}").spheres);  // a bias only
  EXPECT_FALSE(layout(R"({"type":"union","children":[)" + a + R"(,{"type":"box","size":[1,1,1]}]})").spheres);
  EXPECT_FALSE(layout(R"({"type":"difference","children":[)" + a + "," + b + "]}").spheres);
  EXPECT_FALSE(layout(R"({"type":"scale","s":2,"children":[)" + a + "]}").spheres);
  EXPECT_FALSE(layout(R"({"type":"rotate","axis":[0,0,1],"deg":30,"children":[)" + b + "]}").spheres);
  EXPECT_FALSE(layout(R"({"type":"smooth_union","k":0.2,"children":[)" + a + "," + b + "]}").spheres);
  EXPECT_TRUE(layout(R"({"type":"union","children":[{"type":"sphere","r":1,"color":[1,0,0]},)" + b + "]}").spheres);  // colours
}

// When every cylinder, cone and torus has one axis, the layout says which (the interpreter's swizzle
// is then a constant), and boxes that share the cylinders' formula are stored in that axis's frame:
// the tape still gives the pruned tree's values, for each axis. Mixed axes, or none, keep the
// per-instruction axis.
TEST(Prune, OneAxisOfTheAxisSymmetricLeavesIsFoundAndBoxesFollowIt) {
  const std::string box = R"({"type":"translate","v":[0.3,-0.2,0.1],"children":[{"type":"box","size":[1,2,3]}]})";
  const auto cylinder = [](const std::string& axis) {
    return R"({"type":"translate","v":[0.2,0.1,-0.3],"children":[{"type":"cylinder","r":0.5,"h":1.5,"axis":")" + axis +
           R"("}]})";
  };
  const std::string axes[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    SCOPED_TRACE(axes[a]);
    const scene::Scene sc = scene::parse_json_scene(
        R"({"qtrace_scene":1,"root":{"type":"difference","children":[)" + box + "," + cylinder(axes[a]) + "]}}", "axis.json");
    const scene::PrunedScene pruned(sc, {8, 0.125});
    const scene::Tape tape = scene::make_tape(pruned);
    EXPECT_EQ(tape.layout.axis, a);
    EXPECT_NE(tape.glsl.find("#define QT_TAPE_AXIS " + std::to_string(a) + "u"), std::string::npos);
    const double tol = 2e-5 * sc.bounds.diagonal();
    int bad = 0;
    for (const auto& p : random_points(sc, 2'000, 3)) {
      const int cell = pruned.grid().cell_of(p);
      const float v = run_tape(tape, cell < 0 ? pruned.grid().cells() : cell, glm::vec3(p), nullptr);
      bad += !(std::abs(v - pruned.sdf_and_color(glm::dvec3(glm::vec3(p)), nullptr)) <= tol);
    }
    EXPECT_EQ(bad, 0);
  }
  const std::string cone = R"({"type":"cone","r1":0.5,"r2":0.2,"h":1,"axis":"y"})";
  const scene::TapeLayout mixed = layout(R"({"type":"union","children":[)" + cylinder("x") + "," + cone + "]}");
  EXPECT_EQ(mixed.axis, -1);
  EXPECT_EQ(layout(box).axis, -1);  // no axis-symmetric leaf
  EXPECT_EQ(layout(R"({"type":"union","children":[)" + box + "," + cone + "]}").axis, 1);
}

// Spheres of one radius less bias are evaluated as one square root of the least squared distance
// (glsl/prune/tape.glsl, QT_TAPE_SPHERE_RADIUS): the layout says so only when every leaf has it, and
// the shortcut gives the min of the spheres' float32 distances exactly.
TEST(Prune, SpheresOfOneRadiusAreFoundAndTheirShortcutIsExact) {
  const std::string a = R"({"type":"sphere","r":0.5})";
  const std::string b = R"({"type":"translate","v":[2.5,0,0],"children":[{"type":"sphere","r":0.5}]})";
  const std::string c = R"({"type":"translate","v":[0,2,0],"children":[{"type":"sphere","r":0.25}]})";
  const scene::TapeLayout same = layout(R"({"type":"union","children":[)" + a + "," + b + "]}");
  EXPECT_TRUE(same.one_radius);
  EXPECT_EQ(same.radius, 0.5f);
  const scene::TapeLayout offset = layout(R"({"type":"offset","r":0.125,"children":[{"type":"union","children":[)" + a +
                                          "," + b + "]}]}");
  EXPECT_TRUE(offset.one_radius);
  EXPECT_EQ(offset.radius, 0.625f);  // r less the bias of the offset (-0.125)
  EXPECT_FALSE(layout(R"({"type":"union","children":[)" + a + "," + b + "," + c + "]}").one_radius);
  EXPECT_FALSE(layout(R"({"type":"union","children":[)" + a + R"(,{"type":"box","size":[1,1,1]}]})").one_radius);

  // min_i (sqrt(|q_i|^2) - r) == sqrt(min_i |q_i|^2) - r in float32, on random points and centres.
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-4.0f, 4.0f);
  const float r = 0.3f;
  int differ = 0;
  for (int n = 0; n < 20'000; ++n) {
    const glm::vec3 p(u(rng), u(rng), u(rng));
    float least = std::numeric_limits<float>::infinity(), dd = least;
    for (int i = 0; i < 4; ++i) {
      const glm::vec3 q = p + glm::vec3(u(rng), u(rng), u(rng));
      const float d2 = q.x * q.x + q.y * q.y + q.z * q.z;
      least = std::min(least, std::sqrt(d2) - r);
      dd = std::min(dd, d2);
    }
    differ += std::bit_cast<std::uint32_t>(least) != std::bit_cast<std::uint32_t>(std::sqrt(dd) - r);
  }
  EXPECT_EQ(differ, 0);
}

}  // namespace
}  // namespace qtrace::scenegen_test
