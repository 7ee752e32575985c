#include "prune.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <thread>
#include <unordered_map>

namespace qtrace::scene {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Slack of the cell ranges: the half-diagonal grows by 0.1 % and by a few float32 ulps of the grid's
// coordinates, so that a point a rounding error outside a cell (the GPU finds cells in float32)
// still lies inside the region the cell's tree was proven for.
double range_radius(const PruneGrid& g, double half_diagonal) {
  const glm::dvec3 hi = g.hi();
  const double coord = std::max({std::abs(g.lo.x), std::abs(g.lo.y), std::abs(g.lo.z), std::abs(hi.x), std::abs(hi.y),
                                 std::abs(hi.z)});
  return 1.001 * half_diagonal + 4e-7 * coord;
}

// Far cells (PruneSettings::far_sides): a cell of the level above the finest whose |SDF| stays at
// least far_sides cell sides above 0 everywhere in it (|f(c)| - rho >= far_sides * side) gives its
// tree to its sub-cells without pruning them (that tree is exact in the whole cell, so in each
// sub-cell too). Rays cross such a cell in a few long steps, so its larger tree costs little there,
// and the finest level is built only near the surface. With far_sides >= 1 no cell of the finest
// level near the surface (|f| < 2 half-diagonals, PruneStats::mean_primitives_near) is affected:
// the centre of a finest cell inside a far cell has |f| >= far_sides * side >= 2 finest sides > 2
// finest half-diagonals. The default was chosen by measurement (docs/pruning.md, §6).

// One region's tree, linked for evaluation: positions are indices into the tree's node list.
struct Linked {
  std::vector<int> pos_of;  // expression node -> its position in the tree, or -1
  std::vector<int> first_child, last_child, next_sibling;
  std::vector<ExprOp> op;  // each position's operator, read per cell without touching the node
  std::vector<double> val;          // evaluate's values and colours (the build uses batch)
  std::vector<glm::dvec3> col;
  // The build's values: node i's at the k-th of up to kBatch points is batch[i * kBatch + k].
  static constexpr std::size_t kBatch = 8;
  std::vector<double> batch;
  explicit Linked(std::size_t nodes) : pos_of(nodes, -1) {}

  void link(const Expression& e, std::span<const int> tree) {
    const std::size_t n = tree.size();
    first_child.assign(n, -1);
    last_child.assign(n, -1);
    next_sibling.assign(n, -1);
    op.resize(n);
    for (std::size_t i = 0; i < n; ++i) op[i] = e.nodes[static_cast<std::size_t>(tree[i])].op;
    for (std::size_t i = 0; i < n; ++i) pos_of[static_cast<std::size_t>(tree[i])] = static_cast<int>(i);
    for (std::size_t i = 1; i < n; ++i) {
      const int p = pos_of[static_cast<std::size_t>(e.nodes[static_cast<std::size_t>(tree[i])].parent)];
      const auto pi = static_cast<std::size_t>(p);
      if (first_child[pi] < 0) {
        first_child[pi] = static_cast<int>(i);
      } else {
        next_sibling[static_cast<std::size_t>(last_child[pi])] = static_cast<int>(i);
      }
      last_child[pi] = static_cast<int>(i);
    }
  }

  void unlink(std::span<const int> tree) {
    for (int id : tree) pos_of[static_cast<std::size_t>(id)] = -1;
  }

  // Values and colours of every node of the linked tree at p; returns the root's value.
  double evaluate(const Expression& e, const Scene& s, std::span<const int> tree, const glm::dvec3& p) {
    val.resize(tree.size());
    col.resize(tree.size());
    for (std::size_t i = tree.size(); i-- > 0;) {
      const ExprNode& n = e.nodes[static_cast<std::size_t>(tree[i])];
      if (n.op == ExprOp::leaf) {
        val[i] = leaf_value(n, s, p);
        col[i] = n.color;
        continue;
      }
      Fold fold(n);
      for (int c = first_child[i]; c >= 0; c = next_sibling[static_cast<std::size_t>(c)])
        fold.add(val[static_cast<std::size_t>(c)], col[static_cast<std::size_t>(c)]);
      val[i] = fold.value();
      col[i] = fold.color();
    }
    return val[0];
  }

  // Values (no colours: they do not decide what is kept) of every node of the linked tree at up to
  // kBatch points, into batch. Each node's data is read once for all the points.
  void evaluate_batch(const Expression& e, const Scene& s, std::span<const int> tree, std::span<const glm::dvec3> points) {
    const std::size_t m = points.size();
    batch.resize(tree.size() * kBatch);
    for (std::size_t i = tree.size(); i-- > 0;) {
      const ExprNode& n = e.nodes[static_cast<std::size_t>(tree[i])];
      double* v = batch.data() + i * kBatch;
      if (n.op == ExprOp::leaf) {
        leaf_values(n, s, points, v);
        continue;
      }
      int c = first_child[i];
      std::copy_n(batch.data() + static_cast<std::size_t>(c) * kBatch, m, v);
      for (c = next_sibling[static_cast<std::size_t>(c)]; c >= 0; c = next_sibling[static_cast<std::size_t>(c)]) {
        const double* w = batch.data() + static_cast<std::size_t>(c) * kBatch;
        if (n.op == ExprOp::min) {
          for (std::size_t k = 0; k < m; ++k) v[k] = std::min(v[k], w[k]);
        } else if (n.op == ExprOp::max) {
          for (std::size_t k = 0; k < m; ++k) v[k] = std::max(v[k], w[k]);
        } else {
          for (std::size_t k = 0; k < m; ++k) v[k] = fold_step(n.op, v[k], w[k], n.k);
        }
      }
    }
  }
};

// Per-thread working memory of the build, kept over its levels.
struct Scratch {
  Linked tree;
  std::vector<std::uint8_t> keep;  // per position of the tree: kept in the sub-region
  std::vector<int> kept;           // a smooth operator's kept operands (positions), in order
  std::vector<int> out;            // the cell's tree as it is built
  std::vector<int> lists;          // the level's cell trees this thread built, one after the other
  std::vector<std::size_t> block;  // the cells of the current parent region whose trees it stored
  explicit Scratch(std::size_t nodes) : tree(nodes) {}
};

// Marks in sc.keep the operands of the operator at position i of the linked tree (its children, in
// fold order) that can change its value in the cell, given the operands' values at the cell centre
// (position j's is v[j * Linked::kBatch]) and the range radius rho: every operand lies in
// [v - rho, v + rho] over the cell. See docs/pruning.md.
void select_operands(const ExprNode& n, std::size_t i, const double* v, double rho, Scratch& sc) {
  const Linked& t = sc.tree;
  const auto at = [&](int j) { return v[static_cast<std::size_t>(j) * Linked::kBatch]; };
  const auto next = [&](int j) { return t.next_sibling[static_cast<std::size_t>(j)]; };
  const auto keep = [&](int j) { sc.keep[static_cast<std::size_t>(j)] = 1; };
  const int first = t.first_child[i];
  switch (n.op) {
    case ExprOp::min: {
      // An operand whose lowest value is above another's highest is never the minimum.
      double u = kInf;
      for (int j = first; j >= 0; j = next(j)) u = std::min(u, at(j) + rho);
      for (int j = first; j >= 0; j = next(j))
        if (at(j) - rho <= u) keep(j);
      return;
    }
    case ExprOp::max: {
      double l = -kInf;
      for (int j = first; j >= 0; j = next(j)) l = std::max(l, at(j) - rho);
      for (int j = first; j >= 0; j = next(j))
        if (at(j) + rho >= l) keep(j);
      return;
    }
    case ExprOp::smin:
    case ExprOp::smax: {
      // The fold acc <- smin_k(acc, t) leaves acc unchanged where t >= acc + k (the blend is zero
      // there), so an operand at least k above everything kept before it is dropped; the first
      // operand is dropped while the next kept one lies k or more below it (smin_k(t0, t1) = t1).
      // smax is the mirror image: work on the negated ranges.
      const bool min = n.op == ExprOp::smin;
      const auto slo = [&](int j) { return min ? at(j) - rho : -(at(j) + rho); };
      const auto shi = [&](int j) { return min ? at(j) + rho : -(at(j) - rho); };
      std::vector<int>& kept = sc.kept;
      kept.clear();
      double acc_hi = kInf;
      for (int j = first; j >= 0; j = next(j)) {
        if (!kept.empty() && slo(j) >= acc_hi + n.k) continue;
        kept.push_back(j);
        acc_hi = std::min(acc_hi, shi(j));
      }
      std::size_t from = 0;
      while (kept.size() - from >= 2 && slo(kept[from]) >= shi(kept[from + 1]) + n.k) ++from;
      for (std::size_t j = from; j < kept.size(); ++j) keep(kept[j]);
      return;
    }
    case ExprOp::leaf: return;
  }
}

// The tree of a cell (range radius rho) from the tree of the region that holds it, which sc.tree has
// linked and evaluated at the cell's centre (column k of sc.tree.batch), into sc.out; returns the
// value of the cell's tree at its centre.
double prune(const Expression& e, std::span<const int> tree, std::size_t k, double rho, Scratch& sc) {
  std::vector<int>& out = sc.out;
  const double* v = sc.tree.batch.data() + k;
  sc.keep.assign(tree.size(), 0);
  sc.keep[0] = 1;
  out.clear();
  for (std::size_t i = 0; i < tree.size(); ++i) {
    if (!sc.keep[i]) continue;  // dropped (an ancestor was dropped, or the operator dropped it)
    out.push_back(tree[i]);
    if (sc.tree.op[i] != ExprOp::leaf) select_operands(e.nodes[static_cast<std::size_t>(tree[i])], i, v, rho, sc);
  }
  return v[0];
}

std::uint32_t hash_list(std::span<const int> v) {
  std::uint64_t h = 1469598103934665603ull;
  for (int x : v) {
    h ^= static_cast<std::uint32_t>(x);
    h *= 1099511628211ull;
  }
  return static_cast<std::uint32_t>(h ^ (h >> 32));
}

// Runs body(index, scratch) for index in [0, count), one thread per scratch.
template <typename F>
void parallel_for(int count, std::vector<Scratch>& scratch, F body) {
  const int chunk = std::clamp(count / (8 * static_cast<int>(scratch.size())), 1, 64);
  std::atomic<int> next{0};
  auto work = [&](Scratch& sc) {
    for (;;) {
      const int begin = next.fetch_add(chunk);
      if (begin >= count) return;
      for (int i = begin; i < std::min(count, begin + chunk); ++i) body(i, sc);
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < scratch.size(); ++t) pool.emplace_back(work, std::ref(scratch[t]));
  work(scratch[0]);
  for (auto& t : pool) t.join();
}

}  // namespace

PruneSettings auto_prune_settings() {
  PruneSettings s;
  s.resolution = 64;
  s.crowded_resolution = 128;
  s.crowded_primitives = 4.0;
  s.far_sides = 1.0;
  return s;
}

int PruneGrid::cell_of(const glm::dvec3& p) const {
  glm::ivec3 i;
  for (int a = 0; a < 3; ++a) {
    const double g = (p[a] - lo[a]) / cell;
    if (!(g >= 0.0 && g <= double(res[a]))) return -1;
    i[a] = std::min(static_cast<int>(g), res[a] - 1);
  }
  return index(i);
}

PruneGrid prune_grid(const Aabb& box, const PruneSettings& settings) {
  if (settings.resolution < 1) throw std::invalid_argument("prune grid: resolution must be at least 1");
  if (!box.finite()) throw std::invalid_argument("prune grid: the scene box is not finite");
  const glm::dvec3 size = box.size();
  const double longest = std::max({size.x, size.y, size.z});
  const double grown = longest * (1.0 + 2.0 * settings.margin);
  PruneGrid g;
  g.cell = grown > 0.0 ? grown / settings.resolution : 1.0;
  for (int a = 0; a < 3; ++a) {
    const double extent = size[a] + 2.0 * settings.margin * longest;
    g.res[a] = std::max(1, static_cast<int>(std::ceil(extent / g.cell - 1e-9)));
    g.lo[a] = box.center()[a] - 0.5 * g.res[a] * g.cell;
  }
  return g;
}

std::span<const int> PrunedScene::tree(int t) const {
  const auto i = static_cast<std::size_t>(t);
  return {entries_.data() + offsets_[i], offsets_[i + 1] - offsets_[i]};
}

int PrunedScene::tree_at(const glm::dvec3& p) const {
  const int c = grid_.cell_of(p);
  return c < 0 ? 0 : tree_of_cell(c);
}

PrunedScene::PrunedScene(const Scene& scene, const PruneSettings& settings)
    : scene_(&scene), expr_(make_expression(scene)), grid_(prune_grid(scene.bounds, settings)) {
  const auto start = std::chrono::steady_clock::now();
  const bool may_refine = settings.crowded_resolution > settings.resolution;
  build(may_refine ? -1.0 : settings.far_sides);  // far cells are for the finer grid only
  PruneSettings fine = settings;
  fine.resolution = settings.crowded_resolution;
  const PruneGrid fine_grid = may_refine ? prune_grid(scene.bounds, fine) : grid_;
  if (may_refine && stats_.mean_primitives_near > settings.crowded_primitives &&
      fine_grid.cells() <= settings.crowded_max_cells) {
    const double near = stats_.mean_primitives_near;
    grid_ = fine_grid;
    entries_.clear();
    offsets_.clear();
    tree_primitives_.clear();
    cell_tree_.clear();
    stats_ = {};
    build(settings.far_sides);
    stats_.crowded_near = near;
    stats_.crowded_from = settings.resolution;
  }
  stats_.build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

void PrunedScene::build(double far_sides) {
  const Scene& scene = *scene_;
  const std::size_t nodes = expr_.nodes.size();
  if (nodes >= (std::size_t{1} << 26)) throw std::length_error("prune: the expression has more than 2^26 nodes");

  // Distinct trees, deduplicated by content.
  std::unordered_multimap<std::uint32_t, int> by_hash;
  offsets_.push_back(0);
  auto intern = [&](std::span<const int> list, std::uint32_t h) {
    auto [b, e] = by_hash.equal_range(h);
    for (auto it = b; it != e; ++it) {
      const auto t = tree(it->second);
      if (std::equal(t.begin(), t.end(), list.begin(), list.end())) return it->second;
    }
    entries_.insert(entries_.end(), list.begin(), list.end());
    offsets_.push_back(entries_.size());
    const int id = static_cast<int>(offsets_.size()) - 2;
    by_hash.emplace(h, id);
    int leaves = 0;
    for (int i : list) leaves += expr_.nodes[static_cast<std::size_t>(i)].op == ExprOp::leaf;
    tree_primitives_.push_back(leaves);
    return id;
  };
  std::vector<int> full(nodes);
  for (std::size_t i = 0; i < nodes; ++i) full[i] = static_cast<int>(i);
  intern(full, hash_list(full));  // tree 0

  // Levels: the finest is the grid; each coarser one halves the cells per axis, down to at most 4
  // along the longest axis.
  const int longest = std::max({grid_.res.x, grid_.res.y, grid_.res.z});
  int levels = 1;
  while ((longest + (1 << (levels - 1)) - 1) / (1 << (levels - 1)) > 4) ++levels;
  stats_.levels = levels;

  // Each parent region's tree is linked once for all its sub-cells. A sub-cell that keeps all of its
  // parent's tree has the parent's (a cell's tree is a subsequence of its parent's, so the same
  // length means the same list): no copy, no hashing. One that keeps what an earlier sub-cell of the
  // same region kept refers to that sub-cell's list. The others are interned in cell order, so the
  // trees' numbering does not depend on the threads.
  // 16 bytes: the finest level has one per cell.
  struct CellList {
    int tree = -1;  // a known tree (the parent's), or -1: `size` entries of scratch[thread].lists from `offset`
    int same = -1;  // with tree -1: the earlier cell whose list this one repeats (same offset and size), or -1
    std::uint32_t offset = 0;
    std::uint32_t size : 26 = 0;
    std::uint32_t thread : 6 = 0;
  };
  std::vector<Scratch> scratch(std::max(1u, std::min(std::thread::hardware_concurrency(), 16u)), Scratch(nodes));
  std::vector<int> parent_tree(1, 0);  // above the coarsest level: the full tree for the whole box
  std::vector<std::uint8_t> parent_far(1, 0);  // per region of the level above: far from the surface
  glm::ivec3 parent_dims(1);
  std::vector<double> root_values;
  for (int level = 0; level < levels; ++level) {
    const int shift = levels - 1 - level;
    const glm::ivec3 dims = (grid_.res + glm::ivec3((1 << shift) - 1)) / (1 << shift);
    const glm::ivec3 ratio = level == 0 ? dims : glm::ivec3(2);  // sub-cells per parent along each axis
    const int count = dims.x * dims.y * dims.z;
    const bool finest = level == levels - 1;
    std::vector<CellList> lists(static_cast<std::size_t>(count));
    std::vector<std::uint32_t> hashes(static_cast<std::size_t>(count));  // of the stored lists, hashed on the threads
    std::vector<std::uint8_t> far(static_cast<std::size_t>(count), 0);
    if (finest) root_values.assign(static_cast<std::size_t>(count), 0.0);
    for (std::size_t t = 0; t < scratch.size(); ++t) scratch[t].lists.clear();
    const int parents = parent_dims.x * parent_dims.y * parent_dims.z;
    parallel_for(parents, scratch, [&](int pi, Scratch& sc) {
      const int parent = parent_tree[static_cast<std::size_t>(pi)];
      const std::span<const int> ptree = tree(parent);
      const glm::ivec3 pc(pi % parent_dims.x, (pi / parent_dims.x) % parent_dims.y, pi / (parent_dims.x * parent_dims.y));
      const glm::ivec3 first = pc * ratio, last = glm::min(first + ratio, dims);
      const int thread = static_cast<int>(&sc - scratch.data());
      if (parent_far[static_cast<std::size_t>(pi)]) {  // its sub-cells keep its tree (far cells, above)
        for (int z = first.z; z < last.z; ++z)
          for (int y = first.y; y < last.y; ++y)
            for (int x = first.x; x < last.x; ++x) {
              const auto ci = static_cast<std::size_t>((z * dims.y + y) * dims.x + x);
              lists[ci].tree = parent;
              far[ci] = 1;
              if (finest) root_values[ci] = kInf;  // never near the surface (far cells, above)
            }
        return;
      }
      sc.tree.link(expr_, ptree);
      sc.block.clear();
      const auto stored = [&](std::size_t cell) {
        const CellList& l = lists[cell];
        return std::span<const int>(sc.lists.data() + l.offset, static_cast<std::size_t>(l.size));
      };
      // The sub-cells, up to Linked::kBatch at a time: the parent's tree is evaluated at their
      // centres together, then each is pruned.
      std::array<glm::dvec3, Linked::kBatch> centres;
      std::array<double, Linked::kBatch> radii, sides;
      std::array<std::size_t, Linked::kBatch> cells;
      std::size_t m = 0;
      const auto flush = [&] {
        sc.tree.evaluate_batch(expr_, scene, ptree, std::span<const glm::dvec3>(centres.data(), m));
        for (std::size_t k = 0; k < m; ++k) {
          const std::size_t ci = cells[k];
          const double root = prune(expr_, ptree, k, radii[k], sc);
          if (finest) root_values[ci] = root;
          far[ci] = level == levels - 2 && far_sides >= 0.0 && std::abs(root) - radii[k] >= far_sides * sides[k];
          if (sc.out.size() == ptree.size()) {
            lists[ci].tree = parent;
            continue;
          }
          const auto earlier = std::ranges::find_if(sc.block, [&](std::size_t b) { return std::ranges::equal(sc.out, stored(b)); });
          if (earlier != sc.block.end()) {
            lists[ci] = lists[*earlier];
            lists[ci].same = static_cast<int>(*earlier);
          } else {
            if (sc.lists.size() + sc.out.size() > std::numeric_limits<std::uint32_t>::max())
              throw std::length_error("prune: the cell trees of one level exceed 2^32 entries");
            lists[ci] = {-1, -1, static_cast<std::uint32_t>(sc.lists.size()), static_cast<std::uint32_t>(sc.out.size()),
                         static_cast<std::uint32_t>(thread)};
            hashes[ci] = hash_list(sc.out);
            sc.lists.insert(sc.lists.end(), sc.out.begin(), sc.out.end());
            sc.block.push_back(ci);
          }
        }
        m = 0;
      };
      for (int z = first.z; z < last.z; ++z)
        for (int y = first.y; y < last.y; ++y)
          for (int x = first.x; x < last.x; ++x) {
            const glm::ivec3 i(x, y, z);
            const glm::dvec3 lo = grid_.lo + glm::dvec3(i << shift) * grid_.cell;
            const glm::dvec3 hi = grid_.lo + glm::dvec3(glm::min((i + 1) << shift, grid_.res)) * grid_.cell;
            const glm::dvec3 side = hi - lo;
            centres[m] = 0.5 * (lo + hi);
            radii[m] = range_radius(grid_, 0.5 * glm::length(hi - lo));
            sides[m] = std::max({side.x, side.y, side.z});
            cells[m] = static_cast<std::size_t>((z * dims.y + y) * dims.x + x);
            if (++m == Linked::kBatch) flush();
          }
      if (m > 0) flush();
      sc.tree.unlink(ptree);
    });
    // Neighbours along x mostly share a tree: compare with the previous cell's before hashing.
    auto list = [&](const CellList& c) {
      return std::span<const int>(scratch[static_cast<std::size_t>(c.thread)].lists.data() + c.offset, static_cast<std::size_t>(c.size));
    };
    std::vector<int> ids(static_cast<std::size_t>(count));
    for (std::size_t c = 0; c < ids.size(); ++c) {
      const CellList& l = lists[c];
      if (l.tree >= 0) {
        ids[c] = l.tree;
      } else if (l.same >= 0) {
        ids[c] = ids[static_cast<std::size_t>(l.same)];
      } else {
        const std::span<const int> own = list(l);
        const bool same = c > 0 && lists[c - 1].tree < 0 && std::ranges::equal(own, list(lists[c - 1]));
        ids[c] = same ? ids[c - 1] : intern(own, hashes[c]);
      }
    }
    parent_tree = std::move(ids);
    parent_far = std::move(far);
    parent_dims = dims;
  }
  cell_tree_ = std::move(parent_tree);

  stats_.cells = grid_.cells();
  stats_.distinct_trees = trees();
  stats_.tree_entries = entries_.size();
  stats_.expression_nodes = static_cast<int>(nodes);
  double sum = 0, near_sum = 0;
  int near = 0;
  const double near_limit = 2.0 * 0.5 * std::sqrt(3.0) * grid_.cell;
  for (int c = 0; c < stats_.cells; ++c) {
    const int p = primitives(tree_of_cell(c));
    sum += p;
    stats_.max_primitives = std::max(stats_.max_primitives, p);
    if (std::abs(root_values[static_cast<std::size_t>(c)]) < near_limit) {
      near_sum += p;
      ++near;
    }
  }
  stats_.mean_primitives = stats_.cells ? sum / stats_.cells : 0.0;
  stats_.mean_primitives_near = near ? near_sum / near : 0.0;
}

double PrunedScene::sdf_and_color(const glm::dvec3& p, glm::dvec3* color) const {
  thread_local std::unique_ptr<Linked> linked;
  if (!linked || linked->pos_of.size() != expr_.nodes.size()) linked = std::make_unique<Linked>(expr_.nodes.size());
  const auto t = tree(tree_at(p));
  linked->link(expr_, t);
  const double v = linked->evaluate(expr_, *scene_, t, p);
  if (color) *color = linked->col[0];
  linked->unlink(t);
  return v;
}

}  // namespace qtrace::scene
