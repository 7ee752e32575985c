#include "quadric_field.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/pipeline.hpp"
#include "engine/shader_compiler.hpp"
#include "engine/timestamps.hpp"
#include "render/gpu_interface.hpp"
#include "render/scene_buffers.hpp"

namespace qtrace::render {

FieldLayout field_layout(const scene::Aabb& box, std::uint32_t resolution) {
  if (resolution < 2) throw std::invalid_argument("field resolution must be at least 2");
  const glm::dvec3 size = box.size();
  const double longest = std::max({size.x, size.y, size.z});
  if (!(longest > 0)) throw std::invalid_argument("field: empty bounding box");
  // `resolution` points along the longest axis, two of them (one cell each side) outside the box.
  FieldLayout l;
  l.cell = longest / double(resolution - 2 > 0 ? resolution - 2 : 1);
  for (int a = 0; a < 3; ++a) {
    l.res[a] = std::max<std::uint32_t>(2, std::uint32_t(std::ceil(size[a] / l.cell - 1e-9)) + 2);
    const double span = l.res[a] * l.cell;
    l.lo[a] = 0.5 * (box.lo[a] + box.hi[a]) - 0.5 * span;
  }
  return l;
}

namespace {

// Position of cell (x, y) along the Hilbert curve that fills a 2^16 x 2^16 grid.
std::uint64_t hilbert_index(std::uint32_t x, std::uint32_t y) {
  constexpr std::uint32_t n = 1u << 16;
  std::uint64_t d = 0;
  for (std::uint32_t s = n / 2; s > 0; s /= 2) {
    const std::uint32_t rx = (x & s) ? 1 : 0, ry = (y & s) ? 1 : 0;
    d += std::uint64_t(s) * s * ((3 * rx) ^ ry);
    if (ry == 0) {  // rotate the quadrant so that the curve's sub-curves join
      if (rx == 1) {
        x = n - 1 - x;
        y = n - 1 - y;
      }
      std::swap(x, y);
    }
  }
  return d;
}

// The octahedral map of a unit vector onto [0, 2^16)^2: the octahedron |x| + |y| + |z| = 1, its lower
// half folded out over the upper half's square.
glm::uvec2 octahedral_cell(const glm::dvec3& v) {
  const double s = std::abs(v.x) + std::abs(v.y) + std::abs(v.z);
  glm::dvec2 a(v.x / s, v.y / s);
  if (v.z < 0) {
    const auto sign = [](double x) { return x < 0 ? -1.0 : 1.0; };
    a = glm::dvec2((1 - std::abs(a.y)) * sign(a.x), (1 - std::abs(a.x)) * sign(a.y));
  }
  const auto cell = [](double x) { return std::uint32_t(std::clamp((x + 1) * 0.5 * 65536.0, 0.0, 65535.0)); };
  return {cell(a.x), cell(a.y)};
}

}  // namespace

std::vector<glm::vec4> field_ray_directions(std::uint32_t rays) {
  std::vector<glm::dvec3> v(rays);
  std::vector<std::pair<std::uint64_t, std::uint32_t>> order(rays);
  for (std::uint32_t i = 0; i < rays; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / rays, rho = std::sqrt(std::max(1.0 - z * z, 0.0));
    const double phi = i * 2.39996322972865332;  // the golden angle, pi (3 - sqrt 5)
    v[i] = glm::dvec3(rho * std::cos(phi), rho * std::sin(phi), z);
    const glm::uvec2 c = octahedral_cell(v[i]);
    order[i] = {hilbert_index(c.x, c.y), i};
  }
  std::sort(order.begin(), order.end());
  std::vector<glm::vec4> out;
  out.reserve(rays);
  for (const auto& [key, i] : order) out.emplace_back(glm::vec3(v[i]), 0.0f);
  return out;
}

std::uint32_t field_chunk_rays(const FieldLayout& l) {
  constexpr std::uint64_t G = QT_FIELD_GROUP_SIZE, L = QT_FIELD_RAY_INTERLEAVE;
  constexpr std::uint64_t block = L * QT_FIELD_RAYS_PER_INVOCATION, max_groups = 65535;
  const std::uint64_t direct = max_groups * G / (std::uint64_t(l.res.x) * L);
  const std::uint64_t listed = max_groups * (G / L) / (std::uint64_t(l.res.x) * l.res.y);
  return std::uint32_t(std::max<std::uint64_t>(1, std::min(direct, listed)) * block);
}

std::uint32_t field_chunk_layers(const FieldLayout& l, std::uint32_t chunk_rays) {
  constexpr std::uint64_t L = QT_FIELD_RAY_INTERLEAVE, block = L * QT_FIELD_RAYS_PER_INVOCATION;
  constexpr std::uint64_t max_items = 65535 * (QT_FIELD_GROUP_SIZE / L);
  const std::uint64_t blocks = (std::uint64_t(chunk_rays) + block - 1) / block;
  const std::uint64_t layers = max_items / (blocks * l.res.x * l.res.y);
  return std::uint32_t(std::clamp<std::uint64_t>(layers, 1, l.res.z));
}

namespace {

gpu::FieldParams field_params(const FieldLayout& l, const FieldSettings& s) {
  gpu::FieldParams p{};
  p.lo = {float(l.lo.x), float(l.lo.y), float(l.lo.z), float(l.cell)};
  p.res = {l.res.x, l.res.y, l.res.z, s.rays};
  p.tuning = {s.k_margin, s.distance_unit ? 1.0f : 0.0f, s.phase1_threshold, 0};
  p.build = {float(s.hit_tolerance * l.cell), float(s.build_steps), 0, 0};
  return p;
}

struct Passes {
  std::unique_ptr<engine::ComputePipeline> init, rays, compact, finish;
};

}  // namespace

QuadricField::QuadricField(const engine::Context& ctx, const SceneShader& scene, const FieldSettings& settings,
                           SceneEval eval, const FieldProgress& progress)
    : settings_(settings), eval_(eval), layout_(field_layout(scene.bounds, settings.resolution)) {
  stats_.eval = eval;
  using namespace engine;
  if (settings.rays < 1) throw std::invalid_argument("field: at least one ray per grid point");
  // Compile the passes (the work list's only where rays are skipped).
  PipelineDesc desc;
  desc.bindings = {{QT_FIELD_BINDING_IMAGE, vk::DescriptorType::eStorageImage},
                   {QT_FIELD_BINDING_K_BITS, vk::DescriptorType::eStorageBuffer},
                   {QT_FIELD_BINDING_PARAMS, vk::DescriptorType::eUniformBuffer},
                   {QT_FIELD_BINDING_RAYS, vk::DescriptorType::eUniformTexelBuffer},
                   {QT_FIELD_BINDING_WORK, vk::DescriptorType::eStorageBuffer}};
  std::unique_ptr<SceneBuffers> buffers;
  if (eval != SceneEval::inline_glsl) {
    SceneBuffers::add_bindings(desc);
    buffers = SceneBuffers::for_eval(ctx, scene, eval);
  }
  Passes passes;
  auto make = [&](const char* define, const PipelineDesc& d) {
    CompileStats cs;
    CompileRequest request{"field/build_field.comp", {{define, "1"}}, {}};
    if (settings.skip_rays &&
        (std::string_view(define) == "QT_FIELD_PASS_RAYS" || std::string_view(define) == "QT_FIELD_PASS_COMPACT"))
      request.defines.emplace_back("QT_FIELD_SKIP_RAYS", "1");
    add_scene_source(request, scene, eval);
    auto spirv = compile_compute(request, &cs);
    stats_.glslang_ms += cs.milliseconds;
    auto p = std::make_unique<ComputePipeline>(ctx, spirv, d);
    stats_.pipeline_ms += p->creation_ms();
    return p;
  };
  passes.init = make("QT_FIELD_PASS_INIT", desc);
  PipelineDesc rays_desc = desc;
  rays_desc.push_constant_size = sizeof(gpu::FieldRayChunk);
  passes.rays = make("QT_FIELD_PASS_RAYS", rays_desc);
  if (settings.skip_rays) passes.compact = make("QT_FIELD_PASS_COMPACT", rays_desc);
  passes.finish = make("QT_FIELD_PASS_FINISH", desc);

  image_ = std::make_unique<Image>(ctx, ImageDesc{layout_.res.x, layout_.res.y, layout_.res.z,
                                                  vk::Format::eR32G32B32A32Sfloat, false, true});
  stats_.bytes = image_->byte_size();
  Buffer k_bits(ctx, layout_.points() * 4, vk::BufferUsageFlagBits::eStorageBuffer, MemoryKind::device_local);
  params_ = std::make_unique<Buffer>(ctx, sizeof(gpu::FieldParams), vk::BufferUsageFlagBits::eUniformBuffer,
                                     MemoryKind::host_visible);

  // A warm-up on a 1-point grid with one ray JITs the pipelines (lavapipe compiles at the first
  // dispatch), so the timed build below measures the build alone.
  FieldLayout tiny = layout_;
  tiny.res = glm::uvec3(1);
  FieldSettings one = settings;
  one.rays = 1;
  Image warm_image(ctx, ImageDesc{1, 1, 1, vk::Format::eR32G32B32A32Sfloat, false, true});
  Buffer warm_bits(ctx, 4, vk::BufferUsageFlagBits::eStorageBuffer, MemoryKind::device_local);
  Buffer warm_params(ctx, sizeof(gpu::FieldParams), vk::BufferUsageFlagBits::eUniformBuffer, MemoryKind::host_visible);
  const auto wp = field_params(tiny, one);
  warm_params.upload(std::as_bytes(std::span(&wp, 1)));
  const auto fp = field_params(layout_, settings);
  params_->upload(std::as_bytes(std::span(&fp, 1)));

  TimestampQueries stamps(ctx, 2);
  // One submission, timed on the GPU.
  auto timed = [&](auto&& record) {
    ctx.submit_and_wait([&](vk::CommandBuffer cb) {
      stamps.reset(cb);
      stamps.stamp(cb, 0);
      record(cb);
      compute_barrier(cb);
      stamps.stamp(cb, 1);
    });
    return stamps.ms(0, 1);
  };
  const auto directions = [&](std::uint32_t rays) {
    const auto v = field_ray_directions(rays);
    return TexelBuffer(ctx, std::as_bytes(std::span(v)), vk::Format::eR32G32B32A32Sfloat, sizeof(glm::vec4));
  };
  const TexelBuffer warm_rays = directions(1), ray_dirs = directions(settings.rays);
  // The ray pass's work list, large enough for its largest chunk (see below).
  constexpr std::uint32_t G = QT_FIELD_GROUP_SIZE;
  constexpr std::uint32_t L = QT_FIELD_RAY_INTERLEAVE, block = L * QT_FIELD_RAYS_PER_INVOCATION;
  const auto work_bytes = [&](const FieldLayout& l, std::uint32_t rays) {
    const std::uint32_t chunk_rays = std::min(rays, field_chunk_rays(l)), blocks = (chunk_rays + block - 1) / block;
    return sizeof(gpu::FieldWorkHeader) + std::size_t(l.res.x) * l.res.y * field_chunk_layers(l, chunk_rays) * blocks * 4;
  };
  const auto work_usage = vk::BufferUsageFlagBits::eStorageBuffer | vk::BufferUsageFlagBits::eIndirectBuffer |
                          vk::BufferUsageFlagBits::eTransferDst;
  const Buffer warm_work(ctx, work_bytes(tiny, 1), work_usage, MemoryKind::device_local);
  const Buffer work(ctx, work_bytes(layout_, settings.rays), work_usage, MemoryKind::device_local);
  // `warm`: the compacted ray pass runs even without a pilot, so that its pipelines are JITted too.
  auto run = [&](const Image& img, const Buffer& bits, const Buffer& ubo, const TexelBuffer& dirs, const Buffer& list,
                 const FieldLayout& l, std::uint32_t rays, bool warm, const FieldProgress* report) {
    for (auto* p : {passes.init.get(), passes.rays.get(), passes.compact.get(), passes.finish.get()}) {
      if (!p) continue;
      p->set_storage_image(QT_FIELD_BINDING_IMAGE, img);
      p->set_storage_buffer(QT_FIELD_BINDING_K_BITS, bits);
      p->set_uniform_buffer(QT_FIELD_BINDING_PARAMS, ubo);
      p->set_texel_buffer(QT_FIELD_BINDING_RAYS, dirs);
      p->set_storage_buffer(QT_FIELD_BINDING_WORK, list);
      if (buffers) buffers->bind(*p);
    }
    const auto points = std::uint32_t(l.points());
    double ms = timed([&](vk::CommandBuffer cb) { passes.init->dispatch(cb, (points + G - 1) / G, 1, 1); });
    // The ray pass in chunks: a slab of layers of grid points times a range of rays, within the
    // work-group counts that every device supports (field_chunk_rays, field_chunk_layers). Every
    // dispatch has a fixed cost, so a slab is as thick as keeps a chunk within about
    // kChunkTargetMs, measured on the slab before (the first is one layer): a short build runs in
    // two or three chunks, a long one still reports progress and stops on Ctrl-C between chunks of
    // about that time. The field does not depend on the chunks (the rays' order does not matter).
    // A grid point has a whole number of blocks of invocations (render_interface.h), and a chunk's
    // rays whole blocks.
    constexpr double kChunkTargetMs = 250;
    const auto blocks_of = [&](std::uint32_t n) { return (n + block - 1) / block; };
    const std::uint32_t max_rays = field_chunk_rays(l);
    const std::uint32_t ray_chunks = (rays + max_rays - 1) / max_rays;
    const std::uint32_t max_layers = field_chunk_layers(l, std::min(rays, max_rays));
    const std::size_t total = std::size_t(l.res.z) * ray_chunks;  // progress in layers x ray chunks
    const std::uint32_t pilot = settings.skip_rays ? settings.pilot_stride : 0;
    std::size_t done = 0;
    std::uint32_t layers = 1;
    for (std::uint32_t z = 0; z < l.res.z;) {
      const std::uint32_t nz = std::min(layers, l.res.z - z);
      const double before = ms;
      for (std::uint32_t first = 0; first < rays; first += max_rays) {
        const std::uint32_t count = std::min(max_rays, rays - first);
        const auto push = [](const gpu::FieldRayChunk& chunk) { return std::as_bytes(std::span(&chunk, 1)); };
        const auto dispatch = [&](const gpu::FieldRayChunk& chunk) {
          const std::uint32_t groups = std::uint32_t((std::uint64_t(blocks_of(chunk.ray_count)) * L * l.res.x + G - 1) / G);
          ms += timed([&](vk::CommandBuffer cb) { passes.rays->dispatch(cb, groups, l.res.y, nz, push(chunk)); });
        };
        // The pilot (FieldSettings::pilot_stride): every stride-th ray of the chunk first, so that the
        // skips of the full pass below start from a min close to the final one. The full pass then
        // runs over the work list of the blocks that still have a ray to trace (QT_FIELD_PASS_COMPACT).
        const bool piloted = pilot > 1 && count >= 2 * pilot;
        if (piloted) dispatch({first, (count + pilot - 1) / pilot, z, pilot, 0, {}, {}, {}});
        if (piloted || (warm && passes.compact)) {
          const gpu::FieldRayChunk chunk{first, count, z, 1, 1, {}, {}, {}};
          const gpu::FieldWorkHeader empty{0, 1, 1, 0};
          const std::uint32_t compact_groups = (blocks_of(count) * l.res.x + G - 1) / G;
          ms += timed([&](vk::CommandBuffer cb) {
            cb.updateBuffer(list.handle(), 0, sizeof(empty), &empty);
            transfer_to_compute_barrier(cb);
            passes.compact->dispatch(cb, compact_groups, l.res.y, nz, push(chunk));
            compute_to_indirect_barrier(cb);
            passes.rays->dispatch_indirect(cb, list, 0, push(chunk));
          });
        } else {
          dispatch({first, count, z, 1, 0, {}, {}, {}});
        }
        done += nz;
        if (report && *report) (*report)(done, total);
      }
      z += nz;
      const double per_layer = std::max((ms - before) / nz, 1e-3);
      layers = std::uint32_t(std::clamp(std::floor(kChunkTargetMs / per_layer), 1.0, double(max_layers)));
    }
    ms += timed([&](vk::CommandBuffer cb) { passes.finish->dispatch(cb, (points + G - 1) / G, 1, 1); });
    return ms;
  };
  run(warm_image, warm_bits, warm_params, warm_rays, warm_work, tiny, 1, true, nullptr);
  stats_.gpu_ms = run(*image_, k_bits, *params_, ray_dirs, work, layout_, settings.rays, false, &progress);
}

QuadricField::~QuadricField() = default;

std::shared_ptr<const QuadricField> make_field(const engine::Context& ctx, const SceneShader& scene,
                                               const RenderSettings& settings, const FieldProgress& progress) {
  return std::make_shared<QuadricField>(ctx, scene, settings.field,
                                        scene_eval(scene, settings.prune && scene.prune_field, false, settings.prune_mode),
                                        progress);
}

}  // namespace qtrace::render
