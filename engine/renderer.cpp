#include "renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "gpu_interface.hpp"
#include "image.hpp"
#include "pipeline.hpp"
#include "shader_compiler.hpp"
#include "timestamps.hpp"

namespace qtrace::engine {

static_assert(kStatusMiss == QT_STATUS_MISS && kStatusHit == QT_STATUS_HIT && kStatusUnconverged == QT_STATUS_UNCONVERGED);

namespace {

using Vec3 = std::array<double, 3>;
Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double length(const Vec3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }
Vec3 scale(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }

gpu::vec4 v4(const Vec3& a, double w) { return {float(a[0]), float(a[1]), float(a[2]), float(w)}; }

const char* tracer_define(Method m) {
  switch (m) {
    case Method::sphere: return "QT_TRACER_SPHERE";
    case Method::relaxed: return "QT_TRACER_RELAXED";
    case Method::enhanced: return "QT_TRACER_ENHANCED";
    case Method::reference: return "QT_TRACER_REFERENCE";
    case Method::quadric: return "QT_TRACER_QUADRIC";
    case Method::quadric_field: return "QT_TRACER_QUADRIC_FIELD";
  }
  return "";
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

std::string_view method_name(Method m) {
  switch (m) {
    case Method::sphere: return "sphere";
    case Method::relaxed: return "relaxed";
    case Method::enhanced: return "enhanced";
    case Method::reference: return "reference";
    case Method::quadric: return "quadric";
    case Method::quadric_field: return "quadric-field";
  }
  return "?";
}

std::optional<Method> parse_method(std::string_view name) {
  for (Method m : all_methods())
    if (method_name(m) == name) return m;
  return std::nullopt;
}

const std::vector<Method>& all_methods() {
  static const std::vector<Method> methods = {Method::sphere,    Method::relaxed, Method::enhanced,
                                              Method::reference, Method::quadric, Method::quadric_field};
  return methods;
}

bool uses_field(Method m) { return m == Method::quadric || m == Method::quadric_field; }

CameraBasis camera_basis(const CameraSetup& c) {
  Vec3 f = sub(c.target, c.eye);
  const double fl = length(f);
  if (!(fl > 0)) throw std::invalid_argument("camera: eye and target coincide");
  f = scale(f, 1 / fl);
  Vec3 r = cross(f, c.up);
  const double rl = length(r);
  if (!(rl > 1e-9 * length(c.up))) throw std::invalid_argument("camera: up is parallel to the view direction (or zero)");
  r = scale(r, 1 / rl);
  if (!(c.fov_y_deg > 0 && c.fov_y_deg < 180)) throw std::invalid_argument("camera: fov must be in (0, 180) degrees");
  return {c.eye, f, r, cross(r, f), std::tan(c.fov_y_deg * M_PI / 360.0)};
}

struct Renderer::Impl {
  const Context& ctx;
  RenderSettings settings;
  SceneShader scene;
  RenderTiming timing;
  bool float64 = false;
  std::shared_ptr<const QuadricField> field;
  std::unique_ptr<ComputePipeline> pipeline;
  std::unique_ptr<Image> color, aov, normal;

  Impl(const Context& c, const SceneShader& s, const RenderSettings& rs, std::shared_ptr<const QuadricField> f)
      : ctx(c), settings(rs), scene(s) {
    if (settings.width == 0 || settings.height == 0) throw std::invalid_argument("render: empty image");
    if (settings.tile == 0) throw std::invalid_argument("render: tile size 0");
    float64 = settings.method == Method::reference && settings.allow_float64 && ctx.info().float64;

    if (uses_field(settings.method)) {
      field = f ? std::move(f) : std::make_shared<QuadricField>(ctx, scene, settings.field);
      settings.field = field->settings();
      timing.field = field->stats();
    }

    CompileRequest request;
    request.entry_file = "render.comp";
    request.defines = {{tracer_define(settings.method), "1"}};
    if (float64) request.defines.emplace_back("QTRACE_FLOAT64", "1");
    request.virtual_files = {{"scene.glsl", scene.glsl}};
    CompileStats stats;
    auto spirv = compile_compute(request, &stats);
    timing.glslang_ms = stats.milliseconds;
    timing.glslang_cached = stats.cache_hit;
    timing.spirv_words = stats.spirv_words;

    PipelineDesc desc;
    desc.bindings = {{QT_BINDING_COLOR, vk::DescriptorType::eStorageImage},
                     {QT_BINDING_AOV, vk::DescriptorType::eStorageImage},
                     {QT_BINDING_NORMAL, vk::DescriptorType::eStorageImage}};
    if (field) {
      desc.bindings.push_back({QT_BINDING_FIELD, vk::DescriptorType::eStorageImage});
      desc.bindings.push_back({QT_BINDING_FIELD_PARAMS, vk::DescriptorType::eUniformBuffer});
    }
    desc.push_constant_size = sizeof(gpu::RenderParams);
    desc.spec_constants = {spec_float(QT_SPEC_RELAX_OMEGA, settings.relax_omega),
                           spec_float(QT_SPEC_ENHANCED_OMEGA, settings.enhanced_omega)};
    pipeline = std::make_unique<ComputePipeline>(ctx, spirv, desc);
    timing.pipeline_ms = pipeline->creation_ms();

    color = std::make_unique<Image>(ctx, ImageDesc{settings.width, settings.height, 1, vk::Format::eR8G8B8A8Unorm});
    aov = std::make_unique<Image>(ctx, ImageDesc{settings.width, settings.height, 1, vk::Format::eR32G32B32A32Sfloat});
    normal = std::make_unique<Image>(ctx, ImageDesc{settings.width, settings.height, 1, vk::Format::eR32G32B32A32Sfloat});
    pipeline->set_storage_image(QT_BINDING_COLOR, *color);
    pipeline->set_storage_image(QT_BINDING_AOV, *aov);
    pipeline->set_storage_image(QT_BINDING_NORMAL, *normal);
    if (field) {
      pipeline->set_storage_image(QT_BINDING_FIELD, field->image());
      pipeline->set_uniform_buffer(QT_BINDING_FIELD_PARAMS, field->params());
    }
  }

  gpu::RenderParams params() const {
    const CameraBasis cam = camera_basis(settings.camera);
    const double W = settings.width, H = settings.height;
    // The box is padded so that a tracer stopping within its tolerance just outside a face still
    // counts as inside: 1e-3 of the diagonal plus the cone tolerance at the far corner.
    Vec3 size = sub(scene.hi, scene.lo);
    const double diag = length(size);
    double far = 0;
    for (int corner = 0; corner < 8; ++corner) {
      Vec3 p = {corner & 1 ? scene.hi[0] : scene.lo[0], corner & 2 ? scene.hi[1] : scene.lo[1],
                corner & 4 ? scene.hi[2] : scene.lo[2]};
      far = std::max(far, length(sub(p, cam.eye)));
    }
    const double pixel_radius = cam.tan_half_fov / H;
    const double pad = 1e-3 * diag + 2 * pixel_radius * (far + diag) + 1e-6;
    Vec3 lo = {scene.lo[0] - pad, scene.lo[1] - pad, scene.lo[2] - pad};
    Vec3 hi = {scene.hi[0] + pad, scene.hi[1] + pad, scene.hi[2] + pad};
    gpu::RenderParams p{};
    p.eye = v4(cam.eye, cam.tan_half_fov);
    p.right = v4(cam.right, W / H);
    p.up = v4(cam.up, pixel_radius);
    p.forward = v4(cam.forward, 0);
    p.bounds_lo = v4(lo, diag);
    p.bounds_hi = v4(hi, far + 2 * diag + 2 * pad);
    p.image = {settings.width, settings.height, 0, 0};
    p.control = {settings.max_iterations, QT_FLAG_NORMALS | (settings.shade ? QT_FLAG_SHADE : 0u), 0, 0};
    return p;
  }

  // One frame: every tile, each bracketed by timestamps; returns the summed GPU milliseconds.
  // `outputs` = also write normals (and the shaded colour); timed frames trace only.
  double frame(TimestampQueries& stamps, bool outputs) {
    gpu::RenderParams p = params();
    if (!outputs) p.control.y = 0;
    ctx.submit_and_wait([&](vk::CommandBuffer cb) {
      stamps.reset(cb);
      record_tiles(cb, p, &stamps);
    });
    auto values = stamps.read();
    double total = 0;
    for (std::size_t i = 0; i + 1 < values.size(); i += 2)
      total += timestamp_delta_ms(values[i], values[i + 1], ctx.info().timestamp_period_ns, ctx.info().timestamp_valid_bits);
    return total;
  }

  void record_tiles(vk::CommandBuffer cb, gpu::RenderParams p, const TimestampQueries* stamps) const {
    const std::uint32_t T = settings.tile;
    const std::uint32_t tiles_x = (settings.width + T - 1) / T, tiles_y = (settings.height + T - 1) / T;
    std::uint32_t q = 0;
    for (std::uint32_t ty = 0; ty < tiles_y; ++ty)
      for (std::uint32_t tx = 0; tx < tiles_x; ++tx) {
        p.image.z = tx * T;
        p.image.w = ty * T;
        const std::uint32_t w = std::min(T, settings.width - tx * T), h = std::min(T, settings.height - ty * T);
        if (stamps) stamps->stamp(cb, q++);
        pipeline->dispatch(cb, (w + QT_RENDER_GROUP_X - 1) / QT_RENDER_GROUP_X,
                           (h + QT_RENDER_GROUP_Y - 1) / QT_RENDER_GROUP_Y, 1, std::as_bytes(std::span(&p, 1)));
        if (stamps) stamps->stamp(cb, q++);
      }
  }

  RenderResult render() {
    const std::uint32_t T = settings.tile;
    const std::uint32_t tiles_x = (settings.width + T - 1) / T, tiles_y = (settings.height + T - 1) / T;
    TimestampQueries stamps(ctx, 2 * tiles_x * tiles_y);
    timing.frame_ms.clear();
    // The warm-up frame writes every output (lavapipe JITs the pipeline here); the timed frames
    // then trace only, so the times compare methods and not shading. The AOV image they write is
    // identical to the warm-up's (the trace does not depend on the flags).
    timing.first_dispatch_ms = frame(stamps, true);
    for (int i = 0; i < std::max(settings.repeat, 1); ++i) timing.frame_ms.push_back(frame(stamps, false));
    timing.median_ms = median(timing.frame_ms);
    timing.min_ms = *std::min_element(timing.frame_ms.begin(), timing.frame_ms.end());
    timing.max_ms = *std::max_element(timing.frame_ms.begin(), timing.frame_ms.end());

    RenderResult r;
    r.timing = timing;
    r.float64 = float64;
    r.pixel_radius = params().up.w;
    if (field) r.field = field->layout();
    r.images.width = settings.width;
    r.images.height = settings.height;
    auto bytes = color->download();
    r.images.color.resize(bytes.size());
    std::memcpy(r.images.color.data(), bytes.data(), bytes.size());
    r.images.aov = aov->download_as<float>();
    r.images.normal = normal->download_as<float>();
    return r;
  }
};

Renderer::Renderer(const Context& ctx, const SceneShader& scene, const RenderSettings& settings,
                   std::shared_ptr<const QuadricField> field)
    : impl_(std::make_unique<Impl>(ctx, scene, settings, std::move(field))) {}
Renderer::~Renderer() = default;
RenderResult Renderer::render() { return impl_->render(); }

void Renderer::record_frame(vk::CommandBuffer cb, const CameraSetup& camera) {
  impl_->settings.camera = camera;
  gpu::RenderParams p = impl_->params();
  p.control.y = QT_FLAG_SHADE | QT_FLAG_NORMALS;
  impl_->record_tiles(cb, p, nullptr);
}

const Image& Renderer::color_image() const { return *impl_->color; }

}  // namespace qtrace::engine
