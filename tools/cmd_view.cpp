// `qtrace view SCENE`: an interactive window (GLFW). Each frame is rendered by the compute render pass
// and blitted to the window's swapchain. Drag with the left button to orbit, scroll to zoom, keys 1-6
// pick the method (sphere, relaxed, enhanced, reference, quadric, quadric-field), Esc quits.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <vulkan/vulkan.hpp>
// GLFW after Vulkan, so that glfwCreateWindowSurface is declared.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "cli_common.hpp"
#include "error.hpp"
#include "commands.hpp"
#include "glsl_emitter.hpp"
#include "image_io.hpp"
#include "presenter.hpp"
#include "renderer.hpp"
#include "scene.hpp"

namespace qtrace::cli {
namespace {

struct ViewOptions {
  std::string scene, method = "enhanced", size = "640x480", screenshot;
  int iterations = 64, frames = 0;
  EngineOptions engine;
};

// The camera as an orbit around its target: distance, yaw and pitch, with the scene's up.
struct Orbit {
  std::array<double, 3> target, up;
  double distance, yaw, pitch, fov;
  explicit Orbit(const engine::CameraSetup& c) : target(c.target), up(c.up), fov(c.fov_y_deg) {
    const auto b = engine::camera_basis(c);
    std::array<double, 3> d = {c.eye[0] - c.target[0], c.eye[1] - c.target[1], c.eye[2] - c.target[2]};
    distance = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    // Angles in the frame (right, up, back) of the initial view.
    right0 = b.right;
    up0 = b.up;
    back0 = {-b.forward[0], -b.forward[1], -b.forward[2]};
    yaw = pitch = 0;
  }
  engine::CameraSetup camera() const {
    const double cp = std::cos(pitch), sp = std::sin(pitch), cy = std::cos(yaw), sy = std::sin(yaw);
    std::array<double, 3> eye;
    for (int a = 0; a < 3; ++a)
      eye[a] = target[a] + distance * (cp * (cy * back0[a] + sy * right0[a]) + sp * up0[a]);
    return {eye, target, up0, fov};
  }
  std::array<double, 3> right0, up0, back0;
};

struct Input {
  double last_x = 0, last_y = 0, scroll = 0;
  bool dragging = false;
  int method_key = -1;
};

int run_view(const ViewOptions& o) {
  const Size2 size = parse_size(o.size, "--size");
  auto method = engine::parse_method(o.method);
  if (!method) throw UsageError("--method: unknown method '" + o.method + "'");
  if (!o.screenshot.empty()) {
    if (std::filesystem::path(o.screenshot).extension() != ".png") throw UsageError("--screenshot: must end in .png");
    io::check_output_path(o.screenshot);
  }
  scene::Scene sc = scene::load_scene(o.scene);
  const engine::SceneShader shader{scene::emit_glsl(sc), {sc.bounds.lo.x, sc.bounds.lo.y, sc.bounds.lo.z},
                                   {sc.bounds.hi.x, sc.bounds.hi.y, sc.bounds.hi.z}};
  const auto cam = scene::camera_or_default(sc);

  if (!glfwInit()) throw UsageError("qtrace view needs a display (is DISPLAY set? headless: xvfb-run qtrace view ...)");
  struct GlfwGuard {
    ~GlfwGuard() { glfwTerminate(); }
  } guard;
  if (!glfwVulkanSupported()) throw engine::NoDeviceError("GLFW found no Vulkan loader with surface support");
  std::uint32_t n = 0;
  const char** names = glfwGetRequiredInstanceExtensions(&n);
  engine::ContextOptions copts;
  copts.validation = o.engine.validation;
  if (o.engine.device >= 0) copts.device_index = o.engine.device;
  for (std::uint32_t i = 0; i < n; ++i) copts.instance_extensions.emplace_back(names[i]);
  copts.device_extensions = {VK_KHR_SWAPCHAIN_EXTENSION_NAME};
  engine::Context ctx(copts);

  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
  GLFWwindow* window = glfwCreateWindow(size.width, size.height, "qtrace", nullptr, nullptr);
  if (!window) throw UsageError("could not open a window");
  VkSurfaceKHR surface = VK_NULL_HANDLE;
  if (glfwCreateWindowSurface(*ctx.instance(), window, nullptr, &surface) != VK_SUCCESS)
    throw engine::NoDeviceError("could not create a Vulkan surface for the window");
  int code = kExitOk;
  {
    engine::Presenter presenter(ctx, surface, std::uint32_t(size.width), std::uint32_t(size.height));
    engine::RenderSettings settings;
    settings.width = std::uint32_t(size.width);
    settings.height = std::uint32_t(size.height);
    settings.max_iterations = std::uint32_t(o.iterations);
    settings.camera = {{cam.eye.x, cam.eye.y, cam.eye.z}, {cam.target.x, cam.target.y, cam.target.z},
                       {cam.up.x, cam.up.y, cam.up.z}, cam.fov_y_deg};
    settings.method = *method;
    Orbit orbit(settings.camera);
    auto renderer = std::make_unique<engine::Renderer>(ctx, shader, settings);

    Input input;
    glfwSetWindowUserPointer(window, &input);
    glfwSetScrollCallback(window, [](GLFWwindow* w, double, double dy) {
      static_cast<Input*>(glfwGetWindowUserPointer(w))->scroll += dy;
    });
    glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int, int action, int) {
      if (action != GLFW_PRESS) return;
      if (key == GLFW_KEY_ESCAPE) glfwSetWindowShouldClose(w, GLFW_TRUE);
      if (key >= GLFW_KEY_1 && key <= GLFW_KEY_6) static_cast<Input*>(glfwGetWindowUserPointer(w))->method_key = key - GLFW_KEY_1;
    });

    int frame = 0;
    auto last = std::chrono::steady_clock::now();
    while (!glfwWindowShouldClose(window) && (o.frames <= 0 || frame < o.frames)) {
      glfwPollEvents();
      double x, y;
      glfwGetCursorPos(window, &x, &y);
      const bool down = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
      if (down && input.dragging) {
        orbit.yaw -= (x - input.last_x) * 0.01;
        orbit.pitch = std::clamp(orbit.pitch + (y - input.last_y) * 0.01, -1.5, 1.5);
      }
      input.dragging = down;
      input.last_x = x, input.last_y = y;
      if (input.scroll != 0) {
        orbit.distance *= std::pow(0.9, input.scroll);
        input.scroll = 0;
      }
      if (input.method_key >= 0) {
        settings.method = engine::all_methods()[std::size_t(input.method_key)];
        input.method_key = -1;
        ctx.device().waitIdle();
        renderer = std::make_unique<engine::Renderer>(ctx, shader, settings);
      }
      const auto camera = orbit.camera();
      presenter.present(renderer->color_image(), [&](vk::CommandBuffer cb) { renderer->record_frame(cb, camera); });
      ++frame;
      const auto now = std::chrono::steady_clock::now();
      const double ms = std::chrono::duration<double, std::milli>(now - last).count();
      last = now;
      const std::string title = "qtrace - " + std::string(engine::method_name(settings.method)) + " - " +
                                std::to_string(int(ms)) + " ms/frame (keys 1-6: method, drag: orbit, scroll: zoom)";
      glfwSetWindowTitle(window, title.c_str());
    }
    ctx.device().waitIdle();
    if (!o.screenshot.empty()) {
      auto bytes = renderer->color_image().download();
      std::vector<std::uint8_t> rgba(bytes.size());
      std::memcpy(rgba.data(), bytes.data(), bytes.size());
      io::write_png_rgba8(o.screenshot, size.width, size.height, rgba);
      std::printf("wrote %s after %d frames\n", o.screenshot.c_str(), frame);
    }
    code = finish(ctx);
  }
  glfwDestroyWindow(window);
  return code;
}

}  // namespace

void add_view_command(CLI::App& app, Run& run) {
  auto o = std::make_shared<ViewOptions>();
  auto* cmd = app.add_subcommand("view", "Open a window and render a scene interactively (GLFW)");
  cmd->add_option("scene", o->scene, "scene file (.json, .csg, .scad)")->required();
  cmd->add_option("--method", o->method, "starting method (keys 1-6 switch)")->capture_default_str();
  cmd->add_option("--size", o->size, "window size WxH")->capture_default_str();
  cmd->add_option("--iterations", o->iterations, "iteration limit per ray")->capture_default_str();
  cmd->add_option("--frames", o->frames, "quit after this many frames (0: run until closed)");
  cmd->add_option("--screenshot", o->screenshot, "write the last frame to this .png when quitting");
  add_engine_options(*cmd, o->engine);
  cmd->callback([o, &run] { run = [o] { return run_view(*o); }; });
}

}  // namespace qtrace::cli
