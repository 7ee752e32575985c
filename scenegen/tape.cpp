#include "tape.hpp"

#include <algorithm>
#include <limits>
#include <cmath>
#include <bit>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "glsl/prune/tape_interface.h"
#include "glsl_emitter.hpp"
#include "number_format.hpp"

namespace qtrace::scene {
namespace {

constexpr int kMaxStack = 16;

std::uint32_t bits(double x) { return std::bit_cast<std::uint32_t>(static_cast<float>(x)); }

bool hard(ExprOp op) { return op == ExprOp::min || op == ExprOp::max; }

std::uint32_t op_code(ExprOp op) {
  switch (op) {
    case ExprOp::min: return QT_TAPE_OP_MIN;
    case ExprOp::max: return QT_TAPE_OP_MAX;
    case ExprOp::smin: return QT_TAPE_OP_SMIN;
    case ExprOp::smax: return QT_TAPE_OP_SMAX;
    case ExprOp::leaf: break;
  }
  throw std::logic_error("tape: a leaf is not a merge operator");
}

// One instruction before encoding: a leaf (or none) and the operators merged after it.
struct Instruction {
  int leaf = -1;                         // expression node, or -1
  int merges[QT_TAPE_MAX_MERGES] = {};   // operator expression nodes, in order
  int merge_count = 0;
  bool reset = false;
};

// The post-order program of one tree (a pre-order list of kept expression nodes): operators with
// one kept operand disappear, and a kept hard operator inside one of the same kind is merged into it.
// One Program serves every tree of an expression (its scratch is sized for the expression once).
class Program {
 public:
  explicit Program(const Expression& e) : e_(e), pos_(e.nodes.size(), -1) {}

  void build(std::span<const int> tree) {
    tree_ = tree;
    const std::size_t n = tree.size();
    first_.assign(n, -1);
    last_.assign(n, -1);
    next_.assign(n, -1);
    count_.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) pos_[static_cast<std::size_t>(tree[i])] = static_cast<int>(i);
    for (std::size_t i = 1; i < n; ++i) {
      const auto p = static_cast<std::size_t>(pos_[static_cast<std::size_t>(e_.nodes[static_cast<std::size_t>(tree[i])].parent)]);
      if (first_[p] < 0) {
        first_[p] = static_cast<int>(i);
      } else {
        next_[static_cast<std::size_t>(last_[p])] = static_cast<int>(i);
      }
      last_[p] = static_cast<int>(i);
      ++count_[p];
    }
    for (int id : tree) pos_[static_cast<std::size_t>(id)] = -1;
    out_.clear();
    depth_ = max_depth_ = 0;
    emit(0, true);
  }

  const std::vector<Instruction>& instructions() const { return out_; }
  int depth() const { return max_depth_; }

 private:
  const Expression& e_;
  std::vector<int> pos_;  // expression node -> position in the current tree, or -1
  std::span<const int> tree_;
  std::vector<int> first_, last_, next_, count_;  // per position: kept children, in order
  std::vector<Instruction> out_;
  int depth_ = 0, max_depth_ = 0;

  const ExprNode& node(int pos) const { return e_.nodes[static_cast<std::size_t>(tree_[static_cast<std::size_t>(pos)])]; }

  int effective(int pos) const {
    while (node(pos).op != ExprOp::leaf && count_[static_cast<std::size_t>(pos)] == 1) pos = first_[static_cast<std::size_t>(pos)];
    return pos;
  }

  // Emits the operands of operator `op` at `pos` (kept hard operators of the same kind spliced in);
  // returns how many were emitted so far (the first one pushes, the others merge).
  int emit_operands(int pos, ExprOp op, int top, int emitted) {
    for (int c = first_[static_cast<std::size_t>(pos)]; c >= 0; c = next_[static_cast<std::size_t>(c)]) {
      const int ce = effective(c);
      if (hard(op) && node(ce).op == op) {
        emitted = emit_operands(ce, op, top, emitted);
        continue;
      }
      emit(ce, emitted == 0);
      if (emitted++ == 0) continue;
      if (out_.back().merge_count >= int(QT_TAPE_MAX_MERGES)) out_.push_back(Instruction{});
      Instruction& ins = out_.back();
      ins.merges[ins.merge_count++] = tree_[static_cast<std::size_t>(top)];
      --depth_;
    }
    return emitted;
  }

  void emit(int pos, bool first) {
    pos = effective(pos);
    const ExprNode& n = node(pos);
    if (n.op == ExprOp::leaf) {
      Instruction ins;
      ins.leaf = tree_[static_cast<std::size_t>(pos)];
      out_.push_back(ins);
      max_depth_ = std::max(max_depth_, ++depth_);
      return;
    }
    emit_operands(pos, n.op, pos, 0);
    // A smooth node's colour selector is the hard min (max) of its operands, not its value; when it
    // becomes the first operand of its parent, the parent's selector starts at its value.
    if (first && !hard(n.op)) out_.back().reset = true;
  }
};

struct KindParams {
  double p[4] = {0, 0, 0, 0};
  int axis = 0;
};

KindParams params(const Node& n) {
  KindParams k;
  k.axis = static_cast<int>(n.axis);
  switch (n.kind) {
    case NodeKind::sphere: k.p[0] = n.r; break;
    case NodeKind::box: k.p[0] = n.half_size.x, k.p[1] = n.half_size.y, k.p[2] = n.half_size.z; break;
    case NodeKind::cylinder:  // as the box formula's parameters (tape_interface.h)
      k.p[0] = n.r, k.p[1] = std::numeric_limits<double>::infinity(), k.p[2] = n.half_h;
      break;
    case NodeKind::cone: k.p[0] = n.r1, k.p[1] = n.r2, k.p[2] = n.half_h; break;
    case NodeKind::torus: k.p[0] = n.major, k.p[1] = n.r; break;
    case NodeKind::plane: k.p[0] = n.normal.x, k.p[1] = n.normal.y, k.p[2] = n.normal.z, k.p[3] = n.d; break;  // d: into the bias
    default: break;
  }
  return k;
}


// A box's parameters in the frame of axis a, the swizzle prune/tape.glsl applies to q for that
// axis (x: q.yzx, y: q.xzy, z: q): the same box, seen through that swizzle.
KindParams in_axis_frame(KindParams k, int a) {
  const double h[3] = {k.p[0], k.p[1], k.p[2]};
  static constexpr int order[3][3] = {{1, 2, 0}, {0, 2, 1}, {0, 1, 2}};
  for (int i = 0; i < 3; ++i) k.p[i] = h[order[a][i]];
  k.axis = a;
  return k;
}

std::string upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(c >= 'a' && c <= 'z' ? c - 'a' + 'A' : c);
  return out;
}

// The interpreter's stack as named variables (a local array indexed in a loop is not kept in
// registers by every compiler; on lavapipe it made the interpreter 2.5 times slower), and the
// merge steps this scene's instructions can hold, unrolled.
std::string stack_macros(const TapeLayout& L) {
  std::string out, decl = "#define QT_TAPE_STACK_DECLARE float qs0 = 0.0", push = "#define QT_TAPE_PUSH(v)",
                   pop = "#define QT_TAPE_POP(v) qs0 = (v);", cdecl = "#define QT_TAPE_COLOR_DECLARE float qe0 = 0.0",
                   cpush = "#define QT_TAPE_COLOR_PUSH(e, c)", cpop = "#define QT_TAPE_COLOR_POP(e, c) qe0 = (e); qc0 = (c);";
  std::string cvec = "; vec3 qc0 = vec3(0.0)";
  for (int i = 1; i < L.stack; ++i) {
    decl += fmt::format(", qs{} = 0.0", i);
    cdecl += fmt::format(", qe{} = 0.0", i);
    cvec += fmt::format(", qc{} = vec3(0.0)", i);
  }
  for (int i = L.stack - 1; i > 0; --i) {
    push += fmt::format(" qs{} = qs{};", i, i - 1);
    cpush += fmt::format(" qe{} = qe{}; qc{} = qc{};", i, i - 1, i, i - 1);
  }
  push += " qs0 = (v);";
  cpush += " qe0 = (e); qc0 = (c);";
  for (int i = 1; i + 1 < L.stack; ++i) {
    pop += fmt::format(" qs{} = qs{};", i, i + 1);
    cpop += fmt::format(" qe{} = qe{}; qc{} = qc{};", i, i + 1, i, i + 1);
  }
  out += decl + ";\n" + push + "\n" + pop + "\n" + cdecl + cvec + ";\n" + cpush + "\n" + cpop + "\n";
  out += "#define QT_TAPE_MERGES";
  for (int j = 0; j < L.merges; ++j) out += fmt::format(" QT_TAPE_MERGE_STEP({})", j);
  return out + "\n";
}

std::string float_literal(double x) { return (x < 0 ? "-" : "") + format_double(std::abs(static_cast<double>(static_cast<float>(x)))); }

}  // namespace

Tape make_tape(const PrunedScene& ps, bool unpruned) {
  const Expression& e = ps.expression();
  const Scene& s = ps.scene();
  Tape tape;
  TapeLayout& L = tape.layout;

  // What the whole expression needs (every tree is part of it), and the one axis of its
  // axis-symmetric leaves, if they have one (TapeLayout::axis).
  bool affine = false, scaled = false, negated = false, mixed_axes = false;
  for (const ExprNode& n : e.nodes) {
    if (n.op == ExprOp::leaf) {
      const Node& src = s.nodes[static_cast<std::size_t>(n.source)];
      const NodeKind k = src.kind;
      if (std::find(L.kinds.begin(), L.kinds.end(), k) == L.kinds.end()) L.kinds.push_back(k);
      if (k == NodeKind::cylinder || k == NodeKind::cone || k == NodeKind::torus) {
        const int a = static_cast<int>(src.axis);
        if (L.axis == -1) L.axis = a;
        mixed_axes = mixed_axes || L.axis != a;
      }
      affine = affine || !n.translation;
      scaled = scaled || std::abs(n.scale) != 1.0;
      negated = negated || n.scale < 0.0;
    } else {
      L.smooth = L.smooth || !hard(n.op);
    }
  }
  std::sort(L.kinds.begin(), L.kinds.end());
  if (mixed_axes) L.axis = -1;
  L.flat_min = e.nodes.front().op == ExprOp::leaf ||
               (e.nodes.front().op == ExprOp::min && e.nodes.size() == e.nodes.front().children.size() + 1);
  // A union of spheres (particles, lattices, molecules: a common large scene) needs no control word,
  // scale or parameters beyond the radius: each leaf is one texel, halving the interpreter's fetches.
  L.spheres = L.flat_min && !affine && !scaled && !negated && L.kinds == std::vector<NodeKind>{NodeKind::sphere};
  // With one radius for all of them, min_i (|p + o_i| - r) = sqrt(min_i |p + o_i|^2) - r, exactly
  // in float32 as well (sqrt and the subtraction are monotonic): one square root per evaluation.
  if (L.spheres) {
    L.one_radius = true;
    bool first_leaf = true;
    for (const ExprNode& n : e.nodes) {
      if (n.op != ExprOp::leaf) continue;
      const float w = static_cast<float>(params(s.nodes[static_cast<std::size_t>(n.source)]).p[0] - n.bias);
      if (first_leaf) L.radius = w, first_leaf = false;
      L.one_radius = L.one_radius && std::bit_cast<std::uint32_t>(w) == std::bit_cast<std::uint32_t>(L.radius);
    }
  }
  if (L.kinds.size() > QT_TAPE_KIND_MASK) throw std::logic_error("tape: more leaf kinds than the control word holds");
  const auto has = [&](NodeKind k) { return std::find(L.kinds.begin(), L.kinds.end(), k) != L.kinds.end(); };
  // Boxes evaluated by the cylinders' formula (prune/tape.glsl) read q in their axis's frame.
  const bool box_in_axis_frame = L.axis >= 0 && has(NodeKind::box) && has(NodeKind::cylinder);

  // The programs of the trees the cells use (all of them, or only the full one), one after the
  // other. For a scene that is one min over leaves (particles, lattices: most large scenes) a tree's
  // program is implied by the tree, its kept leaves in order, each after the first merged with the
  // min (which is what Program builds), and is not stored.
  const int trees = unpruned ? 1 : ps.trees();
  const bool implied = L.flat_min;
  std::vector<Instruction> programs;
  std::vector<std::size_t> program_start(static_cast<std::size_t>(trees) + 1, 0);
  Program program(e);
  for (int t = 0; t < trees; ++t) {
    const std::span<const int> tree = ps.tree(t);
    const auto ti = static_cast<std::size_t>(t);
    if (implied) {
      program_start[ti + 1] = program_start[ti] + (tree.size() > 1 ? tree.size() - 1 : 1);
      if (tree.size() > 2) L.stack = std::max(L.stack, 2), L.merges = std::max(L.merges, 1);
      continue;
    }
    program.build(tree);
    programs.insert(programs.end(), program.instructions().begin(), program.instructions().end());
    L.stack = std::max(L.stack, program.depth());
    for (const auto& ins : program.instructions()) L.merges = std::max(L.merges, ins.merge_count);
    program_start[ti + 1] = programs.size();
  }
  const std::size_t total = program_start.back();
  auto instruction = [&](int t, std::size_t k) {
    if (!implied) return programs[program_start[static_cast<std::size_t>(t)] + k];
    const std::span<const int> tree = ps.tree(t);
    Instruction ins;
    ins.leaf = tree.size() == 1 ? tree[0] : tree[k + 1];
    if (k > 0) ins.merges[ins.merge_count++] = tree[0];
    return ins;
  };

  // The layout: texels 0 and 1 always, then what the scene needs.
  L.stack = std::max(L.stack, 2);  // a merge reads two slots
  if (L.stack > kMaxStack)
    throw std::length_error(fmt::format("tape: a pruned tree needs {} stack slots, more than the {} the interpreter has",
                                        L.stack, kMaxStack));
  L.texel2 = L.smooth || scaled;
  int next = L.spheres ? 1 : L.texel2 ? 3 : 2;
  if (affine) L.linear_texel = next, next += 3;
  if (L.smooth && L.merges > 2) L.k_texel = next++;
  if (!s.root().uniform_color) L.color_texel = next++;
  L.stride = next;

  // Encode. Tree t's instructions are texels from first[t] on, stride texels each, so the trees are
  // encoded on every hardware thread.
  std::vector<std::uint32_t> first(static_cast<std::size_t>(trees)), count(static_cast<std::size_t>(trees));
  for (int t = 0; t < trees; ++t) {
    const auto ti = static_cast<std::size_t>(t);
    first[ti] = static_cast<std::uint32_t>(program_start[ti] * static_cast<std::size_t>(L.stride));
    count[ti] = static_cast<std::uint32_t>(program_start[ti + 1] - program_start[ti]);
  }
  const bool merge_only = std::any_of(programs.begin(), programs.end(), [](const Instruction& ins) { return ins.leaf < 0; });
  tape.instructions = total;
  tape.texels.resize(4 * total * static_cast<std::size_t>(L.stride));
  auto encode = [&](int tree_begin, int tree_end) {
    for (int t = tree_begin; t < tree_end; ++t) {
      std::uint32_t* word = &tape.texels[4 * static_cast<std::size_t>(first[static_cast<std::size_t>(t)])];
      auto texel = [&](std::uint32_t x, std::uint32_t y, std::uint32_t z, std::uint32_t w) {
        word[0] = x, word[1] = y, word[2] = z, word[3] = w;
        word += 4;
      };
      for (std::size_t n = 0; n < count[static_cast<std::size_t>(t)]; ++n) {
        const Instruction ins = instruction(t, n);
        std::uint32_t ctrl = static_cast<std::uint32_t>(ins.merge_count) << QT_TAPE_MERGES_SHIFT;
        for (int j = 0; j < ins.merge_count; ++j)
          ctrl |= op_code(e.nodes[static_cast<std::size_t>(ins.merges[j])].op) << (QT_TAPE_OPS + 2 * static_cast<std::uint32_t>(j));
        if (ins.reset) ctrl |= 1u << QT_TAPE_RESET_BIT;
        const ExprNode* leaf = ins.leaf >= 0 ? &e.nodes[static_cast<std::size_t>(ins.leaf)] : nullptr;
        KindParams kp;
        double bias = 0.0;
        if (leaf) {
          const Node& src = s.nodes[static_cast<std::size_t>(leaf->source)];
          kp = params(src);
          if (src.kind == NodeKind::box && box_in_axis_frame) kp = in_axis_frame(kp, L.axis);
          const auto code = std::find(L.kinds.begin(), L.kinds.end(), src.kind) - L.kinds.begin() + 1;
          ctrl |= static_cast<std::uint32_t>(code) | static_cast<std::uint32_t>(kp.axis) << QT_TAPE_AXIS_SHIFT;
          if (!L.texel2 && leaf->scale < 0) ctrl |= 1u << QT_TAPE_NEGATE_BIT;
          // A plane's offset joins the bias: scale (n.q - d) + bias = scale n.q + (bias - scale d).
          bias = src.kind == NodeKind::plane ? leaf->bias - leaf->scale * kp.p[3] : leaf->bias;
        }
        auto k = [&](int j) { return j < ins.merge_count ? bits(e.nodes[static_cast<std::size_t>(ins.merges[j])].k) : 0u; };
        const glm::dvec3 o = leaf ? leaf->offset : glm::dvec3(0.0);
        if (L.spheres) {
          // (|p + o| - r) + bias = |p + o| - (r - bias)
          texel(bits(o.x), bits(o.y), bits(o.z), bits(kp.p[0] - bias));
        } else {
          texel(ctrl, bits(o.x), bits(o.y), bits(o.z));
          texel(bits(kp.p[0]), bits(kp.p[1]), bits(kp.p[2]), bits(bias));
        }
        if (L.texel2) texel(leaf ? bits(leaf->scale) : 0u, 0u, k(0), k(1));
        if (L.linear_texel >= 0) {
          const glm::dmat3 m = leaf ? leaf->linear : glm::dmat3(1.0);
          for (int row = 0; row < 3; ++row) texel(bits(m[0][row]), bits(m[1][row]), bits(m[2][row]), 0u);
        }
        if (L.k_texel >= 0) texel(k(2), k(3), k(4), k(5));
        if (L.color_texel >= 0) {
          const glm::dvec3 c = leaf ? leaf->color : glm::dvec3(0.0);
          texel(bits(c.x), bits(c.y), bits(c.z), 0u);
        }
      }
    }
  };
  // Split the trees into runs of about equal instruction counts, one per thread.
  const std::size_t threads = std::clamp<std::size_t>(std::thread::hardware_concurrency(), 1, 16);
  std::vector<int> split(threads + 1, trees);
  split[0] = 0;
  for (std::size_t c = 1; c < threads; ++c)
    split[c] = static_cast<int>(std::lower_bound(program_start.begin(), program_start.end() - 1, c * total / threads) -
                                program_start.begin());
  std::vector<std::thread> pool;
  for (std::size_t c = 1; c < threads; ++c) pool.emplace_back(encode, split[c], split[c + 1]);
  encode(split[0], split[1]);
  for (auto& t : pool) t.join();

  // The cell table: every grid cell, then the full expression.
  const PruneGrid& g = ps.grid();
  tape.cells.resize(4 * (static_cast<std::size_t>(g.cells()) + 1));
  for (int c = 0; c <= g.cells(); ++c) {
    const int t = unpruned || c == g.cells() ? 0 : ps.tree_of_cell(c);
    const auto ti = static_cast<std::size_t>(t);
    std::uint32_t* entry = &tape.cells[4 * static_cast<std::size_t>(c)];
    entry[0] = first[ti], entry[1] = count[ti], entry[2] = static_cast<std::uint32_t>(ps.primitives(t));
    entry[3] = static_cast<std::uint32_t>(t);
  }

  // scene_tape.glsl
  std::string& out = tape.glsl;
  out += "// scene_tape.glsl: generated by qtrace scenegen for the tape interpreter (prune/tape.glsl). Do not edit.\n";
  out += fmt::format("// {} cells ({} x {} x {}), {} trees, {} instructions, {} texels\n", g.cells(), g.res.x, g.res.y,
                     g.res.z, trees, tape.instructions, tape.texel_count());
  out += fmt::format("#define QT_TAPE_STRIDE {}\n#define QT_TAPE_TEXEL2 {}\n#define QT_TAPE_LINEAR_TEXEL {}\n", L.stride,
                     L.texel2 ? 1 : 0, L.linear_texel);
  out += fmt::format("#define QT_TAPE_K_TEXEL {}\n#define QT_TAPE_COLOR_TEXEL {}\n", L.k_texel, L.color_texel);
  out += fmt::format("#define QT_TAPE_STACK {}\n#define QT_TAPE_SMOOTH {}\n#define QT_TAPE_MERGE_ONLY {}\n", L.stack,
                     L.smooth ? 1 : 0, merge_only ? 1 : 0);
  out += fmt::format("#define QT_TAPE_FLAT_MIN {}\n#define QT_TAPE_SPHERES {}\n", L.flat_min ? 1 : 0, L.spheres ? 1 : 0);
  if (L.one_radius) out += fmt::format("#define QT_TAPE_SPHERE_RADIUS {}\n", float_literal(L.radius));
  if (L.axis >= 0) out += fmt::format("#define QT_TAPE_AXIS {}u\n", L.axis);
  out += stack_macros(L);
  for (std::size_t i = 0; i < L.kinds.size(); ++i)
    out += fmt::format("#define QT_TAPE_KIND_{} {}u\n", upper(keyword(L.kinds[i])), i + 1);
  // The library files of the leaf kinds, unless the inlined scene included them already (scene_api.glsl,
  // QT_PRUNE_INLINE_OUTSIDE; it uses every kind the tape does).
  out += "#ifndef QT_TAPE_LIBRARY_INCLUDED\n";
  for (NodeKind k : L.kinds) out += "#include \"" + std::string(kind_info(k).glsl_file) + "\"\n";
  if (L.smooth) out += "#include \"sdf/smooth.glsl\"\n";
  out += "#endif\n";
  out += "#include \"scene_grid.glsl\"\n";
  std::string& grid = tape.grid_glsl;
  grid += "// scene_grid.glsl: generated by qtrace scenegen, the pruning grid (prune/grid.glsl). Do not edit.\n";
  grid += fmt::format("const vec3 QT_TAPE_GRID_LO = vec3({}, {}, {});\n", float_literal(g.lo.x), float_literal(g.lo.y),
                      float_literal(g.lo.z));
  grid += fmt::format("const float QT_TAPE_GRID_INV_CELL = {};\n", float_literal(1.0 / g.cell));
  grid += fmt::format("const ivec3 QT_TAPE_GRID_RES = ivec3({}, {}, {});\n", g.res.x, g.res.y, g.res.z);
  grid += fmt::format("#define QT_TAPE_FULL_ENTRY {}\n", g.cells());
  int guard_count = 0;
  guard_bits(s, &guard_count);
  grid += fmt::format("#define QT_GUARD_TEXELS {}\n", (guard_count + 127) / 128);
  if (L.color_texel < 0) {
    const glm::dvec3 c = s.root().subtree_color;
    out += fmt::format("const vec3 QT_TAPE_UNIFORM_COLOR = vec3({}, {}, {});\n", float_literal(c.x), float_literal(c.y),
                       float_literal(c.z));
  }
  return tape;
}

GuardMasks make_guard_masks(const PrunedScene& ps) {
  const Scene& s = ps.scene();
  const Expression& e = ps.expression();
  int count = 0;
  const std::vector<int> bit = guard_bits(s, &count);
  GuardMasks m;
  m.texels_per_tree = (count + 127) / 128;
  const std::size_t words = 4 * static_cast<std::size_t>(m.texels_per_tree);
  m.texels.assign(words * static_cast<std::size_t>(ps.trees()), 0u);
  std::vector<std::uint8_t> needed(s.nodes.size());
  for (int t = 0; t < ps.trees(); ++t) {
    // A node is needed where a kept leaf lies below it.
    std::fill(needed.begin(), needed.end(), 0);
    for (int node : ps.tree(t)) {
      const ExprNode& n = e.nodes[static_cast<std::size_t>(node)];
      if (n.op == ExprOp::leaf) needed[static_cast<std::size_t>(n.source)] = 1;
    }
    for (std::size_t i = s.nodes.size(); i-- > 1;)  // children after parents in pre-order
      if (needed[i]) needed[static_cast<std::size_t>(s.nodes[i].parent)] = 1;
    std::uint32_t* mask = &m.texels[words * static_cast<std::size_t>(t)];
    for (std::size_t i = 0; i < s.nodes.size(); ++i)
      if (needed[i] && bit[i] >= 0) mask[bit[i] / 32] |= 1u << (bit[i] % 32);
  }
  return m;
}

}  // namespace qtrace::scene
