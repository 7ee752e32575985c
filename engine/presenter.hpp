#pragma once
// Shows an rgba8 image in a window: a swapchain on a surface the caller created (GLFW), and a blit of
// the image into each acquired swapchain image (vkCmdBlitImage converts RGBA to the swapchain's BGRA).
#include <cstdint>
#include <functional>
#include <vector>

#include <vulkan/vulkan_raii.hpp>

namespace qtrace::engine {

class Context;
class Image;

class Presenter {
 public:
  // Takes ownership of `surface`. Throws NoDeviceError if the context's queue cannot present to it.
  Presenter(const Context& ctx, VkSurfaceKHR surface, std::uint32_t width, std::uint32_t height);
  ~Presenter();
  Presenter(const Presenter&) = delete;
  Presenter& operator=(const Presenter&) = delete;

  // Records `record` (which must leave `image` written, in GENERAL layout), blits `image` to the next
  // swapchain image, submits, presents and waits. Returns false when the swapchain must be recreated
  // (window resized); then call resize().
  bool present(const Image& image, const std::function<void(vk::CommandBuffer)>& record);
  void resize(std::uint32_t width, std::uint32_t height);

 private:
  void create_swapchain(std::uint32_t width, std::uint32_t height);
  const Context& ctx_;
  vk::raii::SurfaceKHR surface_;
  vk::raii::SwapchainKHR swapchain_{nullptr};
  std::vector<vk::Image> images_;
  vk::Extent2D extent_;
  vk::raii::CommandPool pool_{nullptr};
  vk::raii::CommandBuffers commands_{nullptr};
  vk::raii::Semaphore acquired_{nullptr};
  std::vector<vk::raii::Semaphore> rendered_;  // one per swapchain image
  vk::raii::Fence fence_{nullptr};
};

}  // namespace qtrace::engine
