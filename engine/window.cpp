#include "window.hpp"

#include <vulkan/vulkan.hpp>
// GLFW after Vulkan, so that glfwCreateWindowSurface is declared.
#define GLFW_INCLUDE_NONE
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include "error.hpp"
#include "image.hpp"
#include "presenter.hpp"

namespace qtrace::engine {

WindowSystem::WindowSystem() {
  if (!glfwInit()) throw NoDisplayError("qtrace view needs a display (is DISPLAY set? headless: xvfb-run qtrace view ...)");
  if (!glfwVulkanSupported()) {
    glfwTerminate();
    throw NoDeviceError("GLFW found no Vulkan loader with surface support");
  }
}

WindowSystem::~WindowSystem() { glfwTerminate(); }

ContextOptions WindowSystem::context_options(ContextOptions base) const {
  std::uint32_t n = 0;
  const char** names = glfwGetRequiredInstanceExtensions(&n);
  for (std::uint32_t i = 0; i < n; ++i) base.instance_extensions.emplace_back(names[i]);
  base.device_extensions.emplace_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
  return base;
}

struct Window::Events {
  double scroll = 0;
  char key = 0;
};

Window::Window(const WindowSystem&, const Context& ctx, std::uint32_t width, std::uint32_t height, const std::string& title)
    : ctx_(ctx), events_(std::make_unique<Events>()) {
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
  window_ = glfwCreateWindow(int(width), int(height), title.c_str(), nullptr, nullptr);
  if (!window_) throw NoDisplayError("could not open a window");
  glfwSetWindowUserPointer(window_, events_.get());
  glfwSetScrollCallback(window_, [](GLFWwindow* w, double, double dy) {
    static_cast<Events*>(glfwGetWindowUserPointer(w))->scroll += dy;
  });
  glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int, int action, int) {
    if (action != GLFW_PRESS) return;
    if (key == GLFW_KEY_ESCAPE) glfwSetWindowShouldClose(w, GLFW_TRUE);
    // GLFW key codes of digits and letters are their ASCII codes.
    if ((key >= GLFW_KEY_0 && key <= GLFW_KEY_9) || (key >= GLFW_KEY_A && key <= GLFW_KEY_Z))
      static_cast<Events*>(glfwGetWindowUserPointer(w))->key = char(key >= GLFW_KEY_A ? key - GLFW_KEY_A + 'a' : key);
  });
  VkSurfaceKHR surface = VK_NULL_HANDLE;
  if (glfwCreateWindowSurface(*ctx.instance(), window_, nullptr, &surface) != VK_SUCCESS) {
    glfwDestroyWindow(window_);
    throw NoDeviceError("could not create a Vulkan surface for the window");
  }
  try {
    presenter_ = std::make_unique<Presenter>(ctx, surface, width, height);
  } catch (...) {
    glfwDestroyWindow(window_);
    throw;
  }
}

Window::~Window() {
  presenter_.reset();  // waits for the device, destroys the swapchain and surface
  glfwDestroyWindow(window_);
}

bool Window::should_close() const { return glfwWindowShouldClose(window_); }

WindowInput Window::poll() {
  glfwPollEvents();
  WindowInput in;
  glfwGetCursorPos(window_, &in.cursor_x, &in.cursor_y);
  in.left_button = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
  in.scroll = events_->scroll;
  in.key = events_->key;
  *events_ = {};
  return in;
}

void Window::set_title(const std::string& title) { glfwSetWindowTitle(window_, title.c_str()); }

void Window::present(const Image& image, const std::function<void(vk::CommandBuffer)>& record) {
  presenter_->present(image, record);
}

}  // namespace qtrace::engine
