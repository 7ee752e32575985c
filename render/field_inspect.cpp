#include "field_inspect.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <numbers>
#include <optional>
#include <random>
#include <thread>

#include <nlohmann/json.hpp>

#include "scenegen/cpu_reference.hpp"

namespace qtrace::render {

std::vector<FieldPoint> decode_field(const std::vector<float>& texels) {
  std::vector<FieldPoint> points(texels.size() / 4);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const float* t = &texels[i * 4];
    const glm::vec3 xyz(t[1], t[2], t[3]);
    // float throughout, in field_decode's order, so that the values are the ones the tracers see.
    const float len = std::sqrt(glm::dot(xyz, xyz));
    FieldPoint& p = points[i];
    p.d = t[0];
    p.valid = len >= 0.5f;
    p.n = p.valid ? xyz / len : glm::vec3(0.0f);
    p.k = std::clamp(len - 2.0f, -1.0f, 1.0f);
  }
  return points;
}

std::size_t field_index(const FieldLayout& l, glm::uvec3 i) {
  return (std::size_t(i.z) * l.res.y + i.y) * l.res.x + i.x;
}

glm::dvec3 field_position(const FieldLayout& l, glm::uvec3 i) { return l.lo + (glm::dvec3(i) + 0.5) * l.cell; }

double field_unit(const FieldLayout& l, const FieldSettings& s, float d) {
  return s.distance_unit ? std::max(std::abs(double(d)), 0.01 * l.cell) : 1.0;
}

FieldSummary summarize_field(const std::vector<FieldPoint>& points) {
  FieldSummary s;
  s.points = points.size();
  std::vector<double> k;
  s.d_min = std::numeric_limits<double>::infinity();
  s.d_max = -s.d_min;
  for (const auto& p : points) {
    s.d_min = std::min(s.d_min, double(p.d));
    s.d_max = std::max(s.d_max, double(p.d));
    if (!p.valid) continue;
    k.push_back(p.k);
    s.k_minus_one += p.k == -1.0f;
  }
  s.valid = k.size();
  s.invalid = s.points - s.valid;
  if (k.empty()) {
    s.k_min = s.k_median = s.k_max = s.k_negative_share = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  std::sort(k.begin(), k.end());
  s.k_min = k.front();
  s.k_max = k.back();
  const std::size_t m = k.size() / 2;
  s.k_median = k.size() % 2 ? k[m] : 0.5 * (k[m - 1] + k[m]);
  s.k_negative_share = double(std::lower_bound(k.begin(), k.end(), 0.0) - k.begin()) / double(k.size());
  return s;
}

FieldSlice field_slice(const FieldLayout& l, const std::vector<FieldPoint>& points, int axis, FieldChannel channel) {
  // (horizontal, vertical) grid axes of the image for a slice across `axis`.
  static constexpr int kAxes[3][2] = {{2, 1}, {0, 2}, {0, 1}};
  const int u = kAxes[axis][0], v = kAxes[axis][1];
  FieldSlice s;
  s.width = int(l.res[u]);
  s.height = int(l.res[v]);
  s.layer = l.res[axis] / 2;
  s.values.resize(std::size_t(s.width) * s.height);
  for (int row = 0; row < s.height; ++row)
    for (int col = 0; col < s.width; ++col) {
      glm::uvec3 i;
      i[axis] = s.layer;
      i[u] = std::uint32_t(col);
      i[v] = std::uint32_t(s.height - 1 - row);  // up is up
      const FieldPoint& p = points[field_index(l, i)];
      s.values[std::size_t(row) * s.width + col] =
          channel == FieldChannel::d ? p.d : p.valid ? p.k : std::numeric_limits<float>::quiet_NaN();
    }
  return s;
}

// ---- Verification ---------------------------------------------------------------------------------

bool quadric_empty_side(double k, const glm::dvec3& n, const glm::dvec3& q) {
  // Paper eq. (2): A = k^2, B = 2(|k| - 1/2), C = -k; g = A rho^2 + B z^2 + C z. S is closed, E open.
  const double A = k * k, B = 2.0 * (std::abs(k) - 0.5), C = -k;
  const double z = glm::dot(q, n);
  const glm::dvec3 radial = q - z * n;
  const double g = A * glm::dot(radial, radial) + z * (B * z + C);
  return k < 0 ? (z < 0 && g < 0) : (z < 0 || g > 0);
}

double largest_k_without(double k, const glm::dvec3& n, const glm::dvec3& q) {
  if (!quadric_empty_side(k, n, q)) return k;
  if (quadric_empty_side(-1.0, n, q)) return std::numeric_limits<double>::quiet_NaN();
  // E grows monotonically with k (docs/quadric-math.md section 2): q is outside E(lo), inside E(hi).
  double lo = -1.0, hi = k;
  for (int i = 0; i < 64 && hi - lo > 0; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (quadric_empty_side(mid, n, q) ? hi : lo) = mid;
  }
  return lo;
}

namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// Where the samples of one grid point are drawn from: the grid's box itself, or a cylinder around
// the quadric's axis that holds E within the ball around the pivot that holds the box, whichever is
// smaller. Both contain E within the box, so rejection (in the box and in E) makes the accepted
// samples uniform there.
struct Proposal {
  bool cylinder = false;
  double z0 = 0, z1 = 0, rho = 0;  // conic units
  glm::dvec3 e1{0.0}, e2{0.0};     // completes the axis n to a frame
};

Proposal proposal_for(double k, const glm::dvec3& n, const glm::dvec3& pivot, double unit, const glm::dvec3& lo,
                      const glm::dvec3& hi) {
  double radius = 0;  // the ball around the pivot that holds the box
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 corner((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z);
    radius = std::max(radius, glm::length(corner - pivot));
  }
  const double r = radius / unit;
  Proposal p;
  if (k >= 0) {
    // E is the half-space behind the pivot and everything outside the conic ahead of it.
    p.z0 = -r, p.z1 = r, p.rho = r;
  } else {
    // E lies behind the pivot, inside the conic: k^2 rho^2 < -B z^2 + |k| s with s = -z. For B > 0 an
    // ellipsoid ending at s = |k| / B, widest at s = |k| / 2B; for B <= 0 it widens without end.
    const double B = 2.0 * (std::abs(k) - 0.5), a = std::abs(k);
    const double depth = B > 0 ? std::min(r, a / B) : r;
    const double s = B > 0 ? std::min(a / (2 * B), depth) : depth;
    const double rho2 = (-B * s * s + a * s) / (k * k);
    p.z0 = -depth, p.z1 = 0;
    // A relative 1e-9 more than the exact width: the cylinder must not cut E's rim by rounding.
    p.rho = std::min(r, std::sqrt(std::max(rho2, 0.0)) * (1 + 1e-9));
  }
  const glm::dvec3 size = hi - lo;
  const double box_volume = size.x * size.y * size.z / (unit * unit * unit);
  const double cylinder_volume = std::numbers::pi * p.rho * p.rho * (p.z1 - p.z0);
  p.cylinder = cylinder_volume < box_volume;
  const glm::dvec3 other = std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  p.e1 = glm::normalize(glm::cross(n, other));
  p.e2 = glm::cross(n, p.e1);
  return p;
}

// The first point of the segment from `from` to `to` that lies within `tolerance` of the surface, by
// sphere tracing with |sdf| (a lower bound of the distance to the surface, so no crossing is stepped
// over); nullopt if the steps run out first.
std::optional<glm::dvec3> first_surface_point(const scene::Scene& scene, const glm::dvec3& from, const glm::dvec3& to,
                                              double tolerance) {
  const double length = glm::length(to - from);
  const glm::dvec3 v = (to - from) / length;
  double t = 0;
  for (int step = 0; step < 4096 && t <= length; ++step) {
    const double r = std::abs(scene::sdf(scene, from + t * v));
    if (r < tolerance) return from + t * v;
    t += r;
  }
  return std::nullopt;
}

PointVerification verify_point(const scene::Scene& scene, const FieldLayout& l, const FieldSettings& s,
                               const FieldPoint& fp, std::size_t index, glm::uvec3 gi, const VerifySettings& v,
                               double tolerance) {
  PointVerification out;
  out.index = index;
  const glm::dvec3 pivot = field_position(l, gi);
  const glm::dvec3 lo = l.lo, hi = l.lo + glm::dvec3(l.res) * l.cell;
  const double unit = field_unit(l, s, fp.d);
  const double k = fp.k;
  const double side = fp.d < 0 ? -1.0 : 1.0;  // the build's rule: d = 0 counts as outside
  const glm::dvec3 n(fp.n);  // the float axis the tracers use, not renormalised
  const Proposal prop = proposal_for(k, n, pivot, unit, lo, hi);
  std::mt19937_64 rng(splitmix64(v.seed ^ splitmix64(index)));
  auto uniform = [&] { return double(rng() >> 11) * 0x1p-53; };
  const std::uint64_t max_draws = std::uint64_t(v.samples) * v.max_draws_per_sample;
  std::uint64_t draws = 0;
  while (out.samples < v.samples && draws < max_draws) {
    ++draws;
    glm::dvec3 p, q;
    if (prop.cylinder) {
      const double z = prop.z0 + uniform() * (prop.z1 - prop.z0);
      const double rho = prop.rho * std::sqrt(uniform());
      const double phi = 2 * std::numbers::pi * uniform();
      q = z * n + rho * (std::cos(phi) * prop.e1 + std::sin(phi) * prop.e2);
      p = pivot + unit * q;
      if (p.x < lo.x || p.y < lo.y || p.z < lo.z || p.x > hi.x || p.y > hi.y || p.z > hi.z) continue;
    } else {
      p = lo + glm::dvec3(uniform(), uniform(), uniform()) * (hi - lo);
      q = (p - pivot) / unit;
    }
    if (!quadric_empty_side(k, n, q)) continue;
    ++out.samples;
    if (!(side * scene::sdf(scene, p) < -tolerance)) continue;
    ++out.wrong_side;
    const double keep = largest_k_without(k, n, q);
    if (std::isnan(keep))
      ++out.unremovable;
    else
      out.extra_margin = std::max(out.extra_margin, k - keep);
    // Seen from the pivot, or behind surface that lies in S? (Steps that run out count as seen.)
    const auto h = first_surface_point(scene, pivot, p, tolerance);
    const glm::dvec3 hq = h ? (*h - pivot) / unit : q;
    if (!quadric_empty_side(k, n, hq)) continue;
    ++out.seen;
    const double keep_seen = largest_k_without(k, n, hq);
    if (std::isnan(keep_seen))
      ++out.seen_unremovable;
    else
      out.seen_extra_margin = std::max(out.seen_extra_margin, k - keep_seen);
  }
  out.draws = draws;
  return out;
}

}  // namespace

FieldVerification verify_field(const scene::Scene& scene, const FieldLayout& layout, const FieldSettings& settings,
                               const std::vector<FieldPoint>& points, const VerifySettings& verify,
                               const std::function<void(std::size_t, std::size_t)>& progress) {
  FieldVerification out;
  out.samples_per_point = verify.samples;
  out.tolerance = verify.tolerance >= 0 ? verify.tolerance : double(settings.hit_tolerance) * layout.cell;
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (points[i].valid) todo.push_back(i);
  out.points_checked = todo.size();
  std::vector<PointVerification> results(todo.size());

  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> failed{false};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&] {
    try {
      for (std::size_t j; (j = next.fetch_add(1)) < todo.size(); done.fetch_add(1)) {
        const std::size_t i = todo[j];
        const glm::uvec3 gi(std::uint32_t(i % layout.res.x), std::uint32_t(i / layout.res.x % layout.res.y),
                            std::uint32_t(i / (std::size_t(layout.res.x) * layout.res.y)));
        results[j] = verify_point(scene, layout, settings, points[i], i, gi, verify, out.tolerance);
      }
    } catch (...) {
      std::lock_guard lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      failed = true;
      next = todo.size();
    }
  };
  const unsigned threads = std::max(1u, verify.threads ? verify.threads : std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
  if (progress) {
    // The calling thread reports; the workers do the sampling.
    pool.emplace_back(work);
    // The callback may throw to cancel: the workers are stopped and joined first.
    try {
      while (done.load() < todo.size() && !failed) {
        progress(done.load(), todo.size());
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    } catch (...) {
      next = todo.size();
      for (auto& t : pool) t.join();
      throw;
    }
  } else {
    work();
  }
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);

  for (const auto& r : results) {
    out.samples += r.samples;
    out.draws += r.draws;
    out.wrong_side += r.wrong_side;
    (points[r.index].d < 0 ? out.outside_solid : out.inside_solid) += r.wrong_side;
    out.unremovable += r.unremovable;
    out.seen += r.seen;
    out.seen_unremovable += r.seen_unremovable;
    out.seen_extra_margin = std::max(out.seen_extra_margin, r.seen_extra_margin);
    out.points_seen += r.seen > 0;
    out.points_short += r.samples < verify.samples;
    if (r.wrong_side == 0) continue;
    ++out.points_failing;
    out.extra_margin = std::max(out.extra_margin, r.extra_margin);
    out.failing.push_back(r);
  }
  return out;
}

// ---- Report ---------------------------------------------------------------------------------------

std::string field_stats_json(const FieldReportContext& ctx, const QuadricField& field,
                             const std::vector<FieldPoint>& points, const FieldSummary& summary,
                             const FieldVerification* verification) {
  using nlohmann::json;
  const FieldLayout& l = field.layout();
  const FieldSettings& s = field.settings();
  const FieldBuildStats& b = field.stats();
  json j = {
      {"scene", {{"file", ctx.scene_file}, {"name", ctx.scene_name}, {"primitives", ctx.primitives}}},
      {"device", {{"name", ctx.device}, {"driver", ctx.driver}, {"host_cpu", ctx.host_cpu}}},
      {"field",
       {{"res", {l.res.x, l.res.y, l.res.z}},
        {"points", l.points()},
        {"lo", {l.lo.x, l.lo.y, l.lo.z}},
        {"cell", l.cell},
        {"rays_per_point", s.rays},
        {"margin", s.k_margin},
        {"unit", field_unit_name(s.distance_unit)},
        {"threshold_cells", s.phase1_threshold},
        {"build_steps", s.build_steps},
        {"hit_tolerance_cells", s.hit_tolerance},
        {"eval", scene_eval_name(field.eval())}}},
      {"build", {{"gpu_ms", b.gpu_ms}, {"glslang_ms", b.glslang_ms}, {"pipeline_ms", b.pipeline_ms}, {"bytes", b.bytes}}},
      {"k",
       {{"valid", summary.valid},
        {"invalid", summary.invalid},
        {"minus_one", summary.k_minus_one},
        {"min", summary.k_min},
        {"median", summary.k_median},
        {"max", summary.k_max},
        {"negative_share", summary.k_negative_share}}},
      {"d", {{"min", summary.d_min}, {"max", summary.d_max}}},
  };
  if (verification) {
    const auto& v = *verification;
    json failing = json::array();
    for (const auto& p : v.failing) {
      const glm::uvec3 gi(std::uint32_t(p.index % l.res.x), std::uint32_t(p.index / l.res.x % l.res.y),
                          std::uint32_t(p.index / (std::size_t(l.res.x) * l.res.y)));
      const glm::dvec3 pos = field_position(l, gi);
      failing.push_back({{"index", {gi.x, gi.y, gi.z}},
                         {"position", {pos.x, pos.y, pos.z}},
                         {"samples", p.samples},
                         {"d", points[p.index].d},
                         {"k", points[p.index].k},
                         {"wrong_side", p.wrong_side},
                         {"unremovable", p.unremovable},
                         {"extra_margin", p.extra_margin},
                         {"seen", p.seen},
                         {"seen_unremovable", p.seen_unremovable},
                         {"seen_extra_margin", p.seen_extra_margin}});
    }
    j["verify"] = {{"samples_per_point", v.samples_per_point},
                   {"region", "the empty side E of each valid grid point's quadric, within the grid's box"},
                   {"tolerance", v.tolerance},
                   {"points_checked", v.points_checked},
                   {"points_short", v.points_short},
                   {"points_failing", v.points_failing},
                   {"samples", v.samples},
                   {"draws", v.draws},
                   {"wrong_side", v.wrong_side},
                   {"inside_solid", v.inside_solid},
                   {"outside_solid", v.outside_solid},
                   {"unremovable", v.unremovable},
                   {"extra_margin", v.extra_margin},
                   {"margin_needed", double(s.k_margin) + v.extra_margin},
                   {"points_seen", v.points_seen},
                   {"seen", v.seen},
                   {"seen_unremovable", v.seen_unremovable},
                   {"seen_extra_margin", v.seen_extra_margin},
                   {"seen_margin_needed", double(s.k_margin) + v.seen_extra_margin},
                   {"failing_points", failing}};
  }
  return j.dump(2) + "\n";
}

}  // namespace qtrace::render
