// `qtrace view SCENE`: an interactive window. Each frame is rendered by the compute render pass and
// shown through the window's swapchain. Drag with the left button to orbit, scroll to zoom, the
// method keys of render/methods.def (1-6) pick the method, Esc quits.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "cli_common.hpp"
#include "interrupt.hpp"
#include "commands.hpp"
#include "engine/window.hpp"
#include "image_io.hpp"
#include "render/camera.hpp"
#include "render/renderer.hpp"
#include "render/scene_shader.hpp"
#include "scenegen/scene.hpp"

namespace qtrace::cli {
namespace {

struct ViewOptions {
  std::string scene, method{render::method_name(render::Method::enhanced)}, size = "640x480", screenshot;
  int iterations = 64, frames = 0;
  PruneCli prune;
  std::string start = "box";
  EngineOptions engine;
};

// The camera as an orbit around its target: distance, yaw and pitch in the frame (right, up, back)
// of the initial view.
struct Orbit {
  glm::dvec3 target, right0, up0, back0;
  double distance, yaw = 0, pitch = 0, fov;
  explicit Orbit(const scene::Camera& c) : target(c.target), fov(c.fov_y_deg) {
    const auto b = render::camera_basis(c);
    distance = glm::length(c.eye - c.target);
    right0 = b.right;
    up0 = b.up;
    back0 = -b.forward;
  }
  scene::Camera camera() const {
    const double cp = std::cos(pitch), sp = std::sin(pitch), cy = std::cos(yaw), sy = std::sin(yaw);
    scene::Camera c;
    c.eye = target + distance * (cp * (cy * back0 + sy * right0) + sp * up0);
    c.target = target;
    c.up = up0;
    c.fov_y_deg = fov;
    return c;
  }
};

// The method whose view key is `key`, if any.
std::optional<render::Method> method_for_key(char key) {
  for (const auto& m : render::methods())
    if (m.view_key == key) return m.method;
  return std::nullopt;
}

int run_view(const ViewOptions& o) {
  const Size2 size = parse_size(o.size, "--size");
  const auto first = render::parse_method(o.method);
  if (!first) throw UsageError("--method: unknown method '" + o.method + "' (known: " + render::method_names() + ")");
  if (!o.screenshot.empty()) {
    require_extension(o.screenshot, ".png", "--screenshot");
    io::check_output_path(o.screenshot);
  }
  const scene::Scene sc = scene::load_scene(o.scene);
  const bool prune = parse_prune_modes(o.prune.modes).front();
  const render::SceneShader shader = render::scene_shader(sc, prune_options(o.prune, prune));
  render::RenderSettings settings = scene_settings(sc, size, o.iterations);
  settings.method = *first;
  settings.prune = prune;
  settings.prune_mode = parse_prune_mode(o.prune);
  settings.from_camera = parse_start_modes(o.start).front();
  render::validate(settings);

  const engine::WindowSystem windows;
  engine::ContextOptions copts;
  copts.validation = o.engine.validation;
  if (o.engine.device >= 0) copts.device_index = o.engine.device;
  const engine::Context ctx(windows.context_options(copts));
  engine::Window window(windows, ctx, settings.width, settings.height, "qtrace");
  Orbit orbit(settings.camera);
  auto renderer = std::make_unique<render::Renderer>(ctx, shader, settings);

  int frame = 0;
  bool dragging = false;
  double last_x = 0, last_y = 0;
  auto last = std::chrono::steady_clock::now();
  // Ctrl-C in the terminal closes the window like its close button.
  while (!window.should_close() && !interrupt_requested() && (o.frames <= 0 || frame < o.frames)) {
    const engine::WindowInput in = window.poll();
    if (in.left_button && dragging) {
      orbit.yaw -= (in.cursor_x - last_x) * 0.01;
      orbit.pitch = std::clamp(orbit.pitch + (in.cursor_y - last_y) * 0.01, -1.5, 1.5);
    }
    dragging = in.left_button;
    last_x = in.cursor_x, last_y = in.cursor_y;
    if (in.scroll != 0) orbit.distance *= std::pow(0.9, in.scroll);
    if (const auto m = method_for_key(in.key)) {
      settings.method = *m;
      ctx.wait_idle();
      renderer = std::make_unique<render::Renderer>(ctx, shader, settings);
    }
    renderer->show(window, orbit.camera());
    ++frame;
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last).count();
    last = now;
    window.set_title("qtrace - " + std::string(render::method_name(settings.method)) + " - " + std::to_string(int(ms)) +
                     " ms/frame (keys: method, drag: orbit, scroll: zoom)");
  }
  ctx.wait_idle();
  if (!o.screenshot.empty()) {
    io::write_png_rgba8(o.screenshot, size.width, size.height, renderer->download_color());
    std::printf("wrote %s after %d frames\n", o.screenshot.c_str(), frame);
  }
  return finish(ctx);
}

}  // namespace

void add_view_command(CLI::App& app, Run& run) {
  auto o = std::make_shared<ViewOptions>();
  auto* cmd = app.add_subcommand("view", "Open a window and render a scene interactively (GLFW)");
  cmd->add_option("scene", o->scene, "scene file (.json, .csg, .scad)")->required();
  std::string keys;
  for (const auto& m : render::methods()) keys += std::string(keys.empty() ? "" : ", ") + m.view_key + " " + std::string(m.name);
  cmd->add_option("--method", o->method, "starting method (keys switch: " + keys + ")")->capture_default_str();
  cmd->add_option("--size", o->size, "window size WxH")->capture_default_str();
  cmd->add_option("--iterations", o->iterations, "iteration limit per ray")->capture_default_str();
  cmd->add_option("--frames", o->frames, "quit after this many frames (0: run until closed)");
  cmd->add_option("--screenshot", o->screenshot, "write the last frame to this .png when quitting");
  add_prune_options(*cmd, o->prune);
  add_start_option(*cmd, o->start);
  add_engine_options(*cmd, o->engine);
  cmd->callback([o, &run] { run = [o] { return run_view(*o); }; });
}

}  // namespace qtrace::cli
