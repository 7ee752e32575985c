#pragma once
// Per-region pruning: for every cell of a grid over the scene's box, the part of the scene's
// expression (scenegen/expression.hpp) that can change the SDF anywhere inside the cell. Inside a
// cell, the pruned expression has exactly the value (and the colour) of the full one: operands are
// dropped only where the operator's result provably does not depend on them (docs/pruning.md has
// the rules and why they are exact).
//
// The rules need a range [lo, hi] of every node over the cell. Every node of the expression is
// 1-Lipschitz in world coordinates, so with c the cell centre and rho its half-diagonal,
// f(c) - rho <= f(p) <= f(c) + rho for every p of the cell: one evaluation per node and cell.
//
// The build is coarse to fine: a cell starts from the tree of its parent cell (an operand dropped in
// a cell stays dropped in all its sub-cells), so each level only re-tests what its parent kept. With
// PruneSettings::far_sides, the finest level prunes only the cells near the surface; the others keep
// their parent's tree. Identical trees are stored once.
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "expression.hpp"
#include "scene.hpp"

namespace qtrace::scene {

struct PruneSettings {
  int resolution = 32;    // cells along the longest axis of the grid's box
  double margin = 0.125;  // the grid's box: the scene box grown by this fraction of its longest side, on every side
  // A crowded scene gets a finer grid: when crowded_resolution > resolution and the cells near the
  // surface keep more than crowded_primitives primitives on average at `resolution`, the grid is
  // built again at crowded_resolution (docs/pruning.md, §6). 0: the grid is `resolution`.
  // ... unless that finer grid would hold more than crowded_max_cells cells (its table, its build
  // and, for a dense scene, its tapes grow with the cells).
  int crowded_resolution = 0;
  double crowded_primitives = 4.0;
  int crowded_max_cells = 1 << 20;
  // A cell of the level above the finest whose |SDF| stays this many cell sides above 0 in the whole
  // cell is far from the surface: its sub-cells keep its tree, unpruned (prune.cpp). Negative: every
  // cell is pruned (the default). With crowded_resolution, only the finer grid has far cells.
  double far_sides = -1.0;
};

// --prune-res auto, the default of render, bench and view (docs/pruning.md §3 and §6): 64 cells along
// the longest axis; 128 for a crowded scene (its cells near the surface keep more than 4 primitives
// on average at 64), if that grid holds at most crowded_max_cells; on that finer grid, a 64-level cell
// whose |SDF| stays a side above 0 gives its tree to its sub-cells (far_sides = 1).
PruneSettings auto_prune_settings();

// A regular grid of cubic cells of edge `cell` from `lo`, `res` cells per axis.
struct PruneGrid {
  glm::dvec3 lo{0.0};
  double cell = 0.0;
  glm::ivec3 res{0};

  int cells() const { return res.x * res.y * res.z; }
  int index(const glm::ivec3& i) const { return (i.z * res.y + i.y) * res.x + i.x; }
  glm::ivec3 coords(int index) const { return {index % res.x, (index / res.x) % res.y, index / (res.x * res.y)}; }
  glm::dvec3 hi() const { return lo + glm::dvec3(res) * cell; }
  // The cell that holds p (cells are half-open [lo, lo + cell) per axis, the last one closed), or -1
  // when p lies outside the grid's box.
  int cell_of(const glm::dvec3& p) const;
};
PruneGrid prune_grid(const Aabb& scene_box, const PruneSettings& settings);

struct PruneStats {
  int cells = 0;
  int distinct_trees = 0;         // trees stored (identical trees once), the full one included
  std::size_t tree_entries = 0;   // node entries of all stored trees
  int expression_nodes = 0;       // of the full expression
  double mean_primitives = 0;     // kept primitives (leaves) per cell, mean over all cells
  double mean_primitives_near = 0;  // the same over the cells near the surface (|f(centre)| < 2 half-diagonals)
  int max_primitives = 0;
  int levels = 0;                 // grids of the coarse-to-fine build
  double build_ms = 0;            // host wall time of the build (both builds when the grid was refined)
  // Set when the scene was crowded at PruneSettings::resolution and the grid was built again at
  // crowded_resolution: the mean_primitives_near of that first grid.
  double crowded_near = 0;
  int crowded_from = 0;           // the first grid's resolution then, else 0
};

class PrunedScene {
 public:
  PrunedScene(const Scene& scene, const PruneSettings& settings = {});

  const Scene& scene() const { return *scene_; }
  const Expression& expression() const { return expr_; }
  const PruneGrid& grid() const { return grid_; }
  const PruneStats& stats() const { return stats_; }

  // The distinct trees: each is its kept expression nodes in pre-order (the root first). Tree 0 is
  // the full expression, used outside the grid.
  int trees() const { return static_cast<int>(offsets_.size()) - 1; }
  std::span<const int> tree(int t) const;
  // The tree of a grid cell.
  int tree_of_cell(int cell) const { return cell_tree_[static_cast<std::size_t>(cell)]; }
  // The tree that holds at p: its cell's, or the full tree outside the grid.
  int tree_at(const glm::dvec3& p) const;
  int primitives(int t) const { return tree_primitives_[static_cast<std::size_t>(t)]; }  // its leaves

  // The scene's SDF (and colour) at p, evaluated through tree_at(p) in double precision: equal to
  // scene::sdf (and scene::color) of cpu_reference.hpp up to the rounding of composed transforms.
  double sdf(const glm::dvec3& p) const { return sdf_and_color(p, nullptr); }
  double sdf_and_color(const glm::dvec3& p, glm::dvec3* color) const;

 private:
  const Scene* scene_;
  Expression expr_;
  PruneGrid grid_;
  PruneStats stats_;
  std::vector<int> entries_;          // the trees' node lists, one after the other
  std::vector<std::size_t> offsets_;  // tree t is entries_[offsets_[t], offsets_[t + 1])
  std::vector<int> tree_primitives_;
  std::vector<int> cell_tree_;

  // The trees of every cell of grid_, and the stats; far_sides as PruneSettings::far_sides.
  void build(double far_sides);
};

}  // namespace qtrace::scene
