#pragma once
// A desktop window (GLFW, X11) that shows rgba8 storage images through a Vulkan swapchain
// (engine/presenter.hpp), with the little input an interactive viewer needs.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include <vulkan/vulkan_raii.hpp>

#include "context.hpp"

struct GLFWwindow;

namespace qtrace::engine {

class Image;
class Presenter;

// GLFW, initialised for the lifetime of the object. Throws NoDisplayError without a display and
// NoDeviceError when GLFW finds no Vulkan loader that can present.
class WindowSystem {
 public:
  WindowSystem();
  ~WindowSystem();
  WindowSystem(const WindowSystem&) = delete;
  WindowSystem& operator=(const WindowSystem&) = delete;

  // `base` plus what a presenting context needs: GLFW's instance extensions and VK_KHR_swapchain.
  ContextOptions context_options(ContextOptions base) const;
};

// What happened since the previous poll.
struct WindowInput {
  double cursor_x = 0, cursor_y = 0;
  bool left_button = false;  // held down now
  double scroll = 0;         // vertical scroll since the previous poll
  char key = 0;              // the last printable key pressed since the previous poll ('1', 'a', ...), or 0
};

class Window {
 public:
  // A fixed-size window on `ctx`'s device (ctx must come from WindowSystem::context_options).
  // Esc or the close button ask it to close.
  Window(const WindowSystem& system, const Context& ctx, std::uint32_t width, std::uint32_t height, const std::string& title);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  bool should_close() const;
  WindowInput poll();
  void set_title(const std::string& title);

  // Records `record` (which must leave `image` written, in GENERAL layout), blits `image` into the
  // window and waits until it is shown.
  void present(const Image& image, const std::function<void(vk::CommandBuffer)>& record);

 private:
  struct Events;
  const Context& ctx_;
  GLFWwindow* window_ = nullptr;
  std::unique_ptr<Events> events_;
  std::unique_ptr<Presenter> presenter_;
};

}  // namespace qtrace::engine
