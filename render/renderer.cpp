#include "renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>

#include "engine/image.hpp"
#include "engine/pipeline.hpp"
#include "engine/shader_compiler.hpp"
#include "engine/timestamps.hpp"
#include "engine/window.hpp"
#include "render/camera.hpp"
#include "render/gpu_interface.hpp"
#include "render/scene_buffers.hpp"

namespace qtrace::render {

static_assert(kStatusMiss == QT_STATUS_MISS && kStatusHit == QT_STATUS_HIT && kStatusUnconverged == QT_STATUS_UNCONVERGED);

namespace {

gpu::vec4 v4(const glm::dvec3& a, double w) { return {float(a.x), float(a.y), float(a.z), float(w)}; }

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<std::uint8_t> as_rgba8(const std::vector<std::byte>& bytes) {
  std::vector<std::uint8_t> rgba(bytes.size());
  std::memcpy(rgba.data(), bytes.data(), bytes.size());
  return rgba;
}

}  // namespace

engine::CompileRequest render_pass_source(const SceneShader& scene, Method method, bool float64, bool with_field,
                                          SceneEval eval, bool inline_outside) {
  if (float64 && eval != SceneEval::inline_glsl) throw std::invalid_argument("render pass: float64 needs the inline scene");
  engine::CompileRequest request;
  request.entry_file = "render.comp";
  if (with_field) request.defines.emplace_back("QT_USES_FIELD", "1");
  if (float64) request.defines.emplace_back("QTRACE_FLOAT64", "1");
  add_scene_source(request, scene, eval, inline_outside);
  request.virtual_files["method.glsl"] = method_glsl(method);
  return request;
}

// The pipeline variants of the render pass (QT_SPEC_OUTPUTS, QT_SPEC_TRACE): the one that writes
// every output, the timed frames' trace-only one, and for the pixels whose rays cannot meet the box,
// the first without a tracer. The timed frames need no such variant: their depth image is filled
// with misses before they trace (record_tiles).
constexpr std::size_t kWithOutputs = 0, kTraceOnly = 1, kMissWithOutputs = 2;

struct Renderer::Impl {
  const engine::Context& ctx;
  RenderSettings settings;
  SceneShader scene;
  RenderTiming timing;
  bool float64 = false;
  SceneEval eval = SceneEval::inline_glsl;
  std::shared_ptr<const QuadricField> field;
  std::unique_ptr<SceneBuffers> buffers;  // tape evaluations
  std::unique_ptr<engine::ComputePipeline> pipeline;
  std::unique_ptr<engine::Image> color, aov, normal, leaves;
  std::unique_ptr<engine::Image> timed_depth;  // what the timed frames write: the depth alone (r32f)
  // Timestamps: a query pair for the timed frames' fill (empty in other frames), then one per tile;
  // made at the first frame.
  std::unique_ptr<engine::TimestampQueries> timestamps;

  Impl(const engine::Context& c, const SceneShader& s, const RenderSettings& rs, std::shared_ptr<const QuadricField> f)
      : ctx(c), settings(rs), scene(s) {
    using namespace engine;
    if (settings.width == 0 || settings.height == 0) throw std::invalid_argument("render: empty image");
    if (settings.tile == 0) throw std::invalid_argument("render: tile size 0");
    eval = scene_eval(scene, settings.prune, is_ground_truth(settings.method), settings.prune_mode);
    float64 = is_ground_truth(settings.method) && settings.allow_float64 && ctx.info().float64 &&
              eval == SceneEval::inline_glsl;

    if (uses_field(settings.method)) {
      field = f ? std::move(f) : make_field(ctx, scene, settings);
      settings.field = field->settings();
      timing.field = field->stats();
    }

    CompileStats stats;
    // Rays from the camera cross the space outside the pruning grid, where the inlined scene is
    // faster than the interpreter on the full expression.
    CompileRequest request = render_pass_source(scene, settings.method, float64, field != nullptr, eval,
                                                inline_outside_grid(scene, eval, settings.from_camera));
    request.defines.insert(request.defines.end(), settings.test_defines.begin(), settings.test_defines.end());
    request.library_dir = settings.glsl_dir;
    auto spirv = compile_compute(request, &stats);
    timing.glslang_ms = stats.milliseconds;
    timing.glslang_cached = stats.cache_hit;
    timing.spirv_words = stats.spirv_words;

    PipelineDesc desc;
    desc.bindings = {{QT_BINDING_COLOR, vk::DescriptorType::eStorageImage},
                     {QT_BINDING_AOV, vk::DescriptorType::eStorageImage},
                     {QT_BINDING_NORMAL, vk::DescriptorType::eStorageImage},
                     {QT_BINDING_TIMED_DEPTH, vk::DescriptorType::eStorageImage}};
    if (field) {
      desc.bindings.push_back({QT_BINDING_FIELD, vk::DescriptorType::eStorageImage});
      desc.bindings.push_back({QT_BINDING_FIELD_PARAMS, vk::DescriptorType::eUniformBuffer});
    }
    if (eval != SceneEval::inline_glsl) SceneBuffers::add_bindings(desc);
    if (counts_leaves()) desc.bindings.push_back({QT_BINDING_LEAVES, vk::DescriptorType::eStorageImage});
    desc.push_constant_size = sizeof(gpu::RenderParams);
    desc.spec_constants = {spec_float(QT_SPEC_RELAX_OMEGA, settings.relax_omega),
                           spec_float(QT_SPEC_ENHANCED_OMEGA, settings.enhanced_omega)};
    // Variant 0 (kWithOutputs) writes every output; variant 1 (kTraceOnly) is the timed frames'
    // trace-only pass; variant 2 (kMissWithOutputs) is variant 0 without the tracer.
    pipeline = std::make_unique<ComputePipeline>(
        ctx, spirv, desc, PipelineVariants{{spec_uint(QT_SPEC_OUTPUTS, 0)}, {spec_uint(QT_SPEC_TRACE, 0)}});
    timing.pipeline_ms = pipeline->creation_ms();

    color = std::make_unique<Image>(ctx, ImageDesc{settings.width, settings.height, 1, vk::Format::eR8G8B8A8Unorm});
    aov = std::make_unique<Image>(ctx, ImageDesc{settings.width, settings.height, 1, vk::Format::eR32G32B32A32Sfloat});
    normal = std::make_unique<Image>(ctx, ImageDesc{settings.width, settings.height, 1, vk::Format::eR32G32B32A32Sfloat});
    timed_depth = std::make_unique<Image>(ctx, ImageDesc{settings.width, settings.height, 1, vk::Format::eR32Sfloat});
    pipeline->set_storage_image(QT_BINDING_COLOR, *color);
    pipeline->set_storage_image(QT_BINDING_AOV, *aov);
    pipeline->set_storage_image(QT_BINDING_NORMAL, *normal);
    pipeline->set_storage_image(QT_BINDING_TIMED_DEPTH, *timed_depth);
    if (field) {
      pipeline->set_storage_image(QT_BINDING_FIELD, field->image());
      pipeline->set_uniform_buffer(QT_BINDING_FIELD_PARAMS, field->params());
    }
    if (eval != SceneEval::inline_glsl) {
      buffers = SceneBuffers::for_eval(ctx, scene, eval);
      buffers->bind(*pipeline);
      if (counts_leaves()) {
        leaves = std::make_unique<Image>(ctx, ImageDesc{settings.width, settings.height, 1, vk::Format::eR32Sfloat});
        pipeline->set_storage_image(QT_BINDING_LEAVES, *leaves);
      }
    }
  }

  // Pruned evaluations count the leaves of the cell trees they use.
  bool counts_leaves() const { return eval != SceneEval::inline_glsl; }

  gpu::RenderParams params() const {
    const CameraBasis cam = camera_basis(settings.camera);
    const double W = settings.width, H = settings.height;
    // The box is padded so that a tracer stopping within its tolerance just outside a face still
    // counts as inside: 1e-3 of the diagonal plus the cone tolerance at the far corner.
    const scene::Aabb& box = scene.bounds;
    const double diag = box.diagonal();
    double far = 0;
    for (int corner = 0; corner < 8; ++corner) {
      const glm::dvec3 p(corner & 1 ? box.hi.x : box.lo.x, corner & 2 ? box.hi.y : box.lo.y, corner & 4 ? box.hi.z : box.lo.z);
      far = std::max(far, glm::length(p - cam.eye));
    }
    const double pixel_radius = cam.tan_half_fov / H;
    const double pad = 1e-3 * diag + 2 * pixel_radius * (far + diag) + 1e-6;
    gpu::RenderParams p{};
    p.eye = v4(cam.eye, cam.tan_half_fov);
    p.right = v4(cam.right, W / H);
    p.up = v4(cam.up, pixel_radius);
    p.forward = v4(cam.forward, 0);
    p.bounds_lo = v4(box.lo - glm::dvec3(pad), diag);
    p.bounds_hi = v4(box.hi + glm::dvec3(pad), far + 2 * diag + 2 * pad);
    p.image = {settings.width, settings.height, 0, 0};
    p.control = {settings.max_iterations, QT_FLAG_NORMALS | (settings.shade ? QT_FLAG_SHADE : 0u),
                 settings.from_camera ? QT_START_CAMERA : QT_START_BOX, 0};
    return p;
  }

  // One frame: every tile, each bracketed by timestamps; returns the summed GPU milliseconds.
  // `outputs` = also write normals (and the shaded colour); timed frames trace only, with the
  // pipeline variant that holds no code for the outputs.
  double frame(engine::TimestampQueries& stamps, bool outputs) {
    gpu::RenderParams p = params();
    if (!outputs) p.control.y = 0;
    ctx.submit_and_wait([&](vk::CommandBuffer cb) {
      stamps.reset(cb);
      record_tiles(cb, p, &stamps, outputs ? kWithOutputs : kTraceOnly);
    });
    auto values = stamps.read();
    double total = 0;
    for (std::size_t i = 0; i + 1 < values.size(); i += 2)
      total += engine::timestamp_delta_ms(values[i], values[i + 1], ctx.info().timestamp_period_ns,
                                          ctx.info().timestamp_valid_bits);
    return total;
  }

  // The pixels that are traced: with rays from the box's entry, those whose rays can meet the padded
  // box the pass clips to (as float32, as the shader reads it), widened by 2 pixels for the shader's
  // float32 ray directions; every pixel with rays from the camera, which march outside the box too.
  PixelRect traced_pixels(const gpu::RenderParams& p) const {
    const int W = int(settings.width), H = int(settings.height);
    if (settings.from_camera || settings.trace_all_pixels) return {0, 0, W, H};
    const glm::dvec3 lo(p.bounds_lo.x, p.bounds_lo.y, p.bounds_lo.z), hi(p.bounds_hi.x, p.bounds_hi.y, p.bounds_hi.z);
    const glm::dvec3 grow(1e-6 * (glm::length(hi - lo) + std::max(glm::length(lo), glm::length(hi))));
    return box_pixels(camera_basis(settings.camera), lo - grow, hi + grow, W, H, 2.0);
  }

  // Every tile, each bracketed by timestamps. In a tile, the traced pixels (traced_pixels) run the
  // pipeline variant `variant`; the rest of the tile holds misses (docs/tracers.md, "Pixels whose
  // rays miss the box"). With outputs, the variant without a tracer writes them, every output as the
  // tracing pass would; a timed frame's one output, the depth, is first filled with the miss's +inf,
  // the way a depth buffer is cleared, in a bracket of its own (the first). Each dispatch writes
  // exactly its rectangle (RenderParams.control.w).
  void record_tiles(vk::CommandBuffer cb, gpu::RenderParams p, const engine::TimestampQueries* stamps,
                    std::size_t variant) const {
    const int T = int(settings.tile), W = int(settings.width), H = int(settings.height);
    const PixelRect traced = traced_pixels(p);
    std::uint32_t q = 0;
    if (stamps) stamps->stamp(cb, q++);
    if (variant == kTraceOnly) timed_depth->record_fill(cb, {std::numeric_limits<float>::infinity(), 0.0f, 0.0f, 0.0f});
    if (stamps) stamps->stamp(cb, q++);
    auto dispatch = [&](const PixelRect& r, std::size_t v) {
      if (r.empty()) return;
      p.image.z = std::uint32_t(r.x0);
      p.image.w = std::uint32_t(r.y0);
      p.control.w = std::uint32_t(r.x1) | std::uint32_t(r.y1) << 16;
      const auto w = std::uint32_t(r.x1 - r.x0), h = std::uint32_t(r.y1 - r.y0);
      pipeline->dispatch(cb, (w + QT_RENDER_GROUP_X - 1) / QT_RENDER_GROUP_X, (h + QT_RENDER_GROUP_Y - 1) / QT_RENDER_GROUP_Y,
                         1, std::as_bytes(std::span(&p, 1)), v);
    };
    for (int y0 = 0; y0 < H; y0 += T)
      for (int x0 = 0; x0 < W; x0 += T) {
        const PixelRect tile{x0, y0, std::min(W, x0 + T), std::min(H, y0 + T)};
        PixelRect t{std::max(tile.x0, traced.x0), std::max(tile.y0, traced.y0), std::min(tile.x1, traced.x1),
                    std::min(tile.y1, traced.y1)};
        if (t.empty()) t = {tile.x0, tile.y0, tile.x0, tile.y0};
        if (stamps) stamps->stamp(cb, q++);
        dispatch(t, variant);
        if (variant == kWithOutputs) {
          // The rest of the tile: the rows above and below t, then the columns beside it.
          dispatch({tile.x0, tile.y0, tile.x1, t.y0}, kMissWithOutputs);
          dispatch({tile.x0, t.y1, tile.x1, tile.y1}, kMissWithOutputs);
          dispatch({tile.x0, t.y0, t.x0, t.y1}, kMissWithOutputs);
          dispatch({t.x1, t.y0, tile.x1, t.y1}, kMissWithOutputs);
        }
        if (stamps) stamps->stamp(cb, q++);
      }
  }

  engine::TimestampQueries& stamps() {
    if (!timestamps) {
      const std::uint32_t T = settings.tile;
      const std::uint32_t tiles_x = (settings.width + T - 1) / T, tiles_y = (settings.height + T - 1) / T;
      timestamps = std::make_unique<engine::TimestampQueries>(ctx, 2 * tiles_x * tiles_y + 2);
    }
    return *timestamps;
  }

  // Two warm-up frames, each the first of its pipeline variant (lavapipe JITs it there): one of the
  // trace-only variant, then one that writes every output. The timed frames then trace only, so the
  // times compare methods and not shading, and write the depth alone; the AOV image stays the
  // warm-up's, and the timed frames' depth is its depth (the trace is the same code; tested).
  void warm_up() {
    timing.frame_ms.clear();
    timing.trace_first_dispatch_ms = frame(stamps(), false);
    timing.first_dispatch_ms = frame(stamps(), true);
  }

  void timed_frame() { timing.frame_ms.push_back(frame(stamps(), false)); }

  RenderResult result() {
    if (timing.frame_ms.empty()) throw std::logic_error("render: no timed frame");
    timing.median_ms = median(timing.frame_ms);
    timing.min_ms = *std::min_element(timing.frame_ms.begin(), timing.frame_ms.end());
    timing.max_ms = *std::max_element(timing.frame_ms.begin(), timing.frame_ms.end());

    RenderResult r;
    r.timing = timing;
    r.float64 = float64;
    r.eval = eval;
    r.pixel_radius = params().up.w;
    if (field) r.field = field->layout();
    r.images.width = settings.width;
    r.images.height = settings.height;
    r.images.color = as_rgba8(color->download());
    r.images.aov = aov->download_as<float>();
    r.images.normal = normal->download_as<float>();
    if (leaves) r.images.leaves = leaves->download_as<float>();
    return r;
  }
};

Renderer::Renderer(const engine::Context& ctx, const SceneShader& scene, const RenderSettings& settings,
                   std::shared_ptr<const QuadricField> field) {
  // The shared checks, here as well as in the front ends: bench and the tests construct renderers
  // from settings they did not validate (a scene's fov_y reaches the pixel-slope check this way).
  validate(settings);
  impl_ = std::make_unique<Impl>(ctx, scene, settings, std::move(field));
}
Renderer::~Renderer() = default;
const RenderSettings& Renderer::settings() const { return impl_->settings; }
void Renderer::warm_up() { impl_->warm_up(); }
void Renderer::timed_frame() { impl_->timed_frame(); }
RenderResult Renderer::result() { return impl_->result(); }
RenderResult Renderer::render() {
  impl_->warm_up();
  for (int i = 0; i < std::max(impl_->settings.repeat, 1); ++i) impl_->timed_frame();
  return impl_->result();
}

void Renderer::show(engine::Window& window, const scene::Camera& camera) {
  impl_->settings.camera = camera;
  gpu::RenderParams p = impl_->params();
  p.control.y = QT_FLAG_SHADE | QT_FLAG_NORMALS;
  window.present(*impl_->color, [&](vk::CommandBuffer cb) { impl_->record_tiles(cb, p, nullptr, kWithOutputs); });
}

std::vector<std::uint8_t> Renderer::download_color() const { return as_rgba8(impl_->color->download()); }
std::vector<float> Renderer::download_aov() const { return impl_->aov->download_as<float>(); }
std::vector<float> Renderer::download_timed_depth() const { return impl_->timed_depth->download_as<float>(); }

}  // namespace qtrace::render
