#pragma once
// The Vulkan instance, the chosen physical device, its compute queue, and one-shot submission.
// Every other engine object is created against a Context and must not outlive it.
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <vulkan/vulkan_raii.hpp>

namespace qtrace::engine {

struct ContextOptions {
  bool validation = false;                  // VK_LAYER_KHRONOS_validation; also on when QTRACE_VALIDATION=1
  std::optional<int> device_index;          // pick this device (index in `qtrace devices`); else QTRACE_DEVICE; else auto
  std::vector<std::string> instance_extensions;  // e.g. the surface extensions GLFW needs
  std::vector<std::string> device_extensions;    // e.g. VK_KHR_swapchain
};

// What we know of a physical device, and why it was rejected (empty = usable).
struct DeviceCandidate {
  int index = 0;
  std::string name;
  std::string type;           // "discrete GPU", "integrated GPU", "CPU", ...
  std::string driver;         // driver name and info
  std::uint32_t api_version = 0;
  std::vector<std::string> rejections;
};

struct DeviceInfo {
  std::string name;
  std::string driver;         // e.g. "llvmpipe: Mesa 22.3.6 (LLVM 15.0.6)"
  std::string type;
  std::string api_version;    // "1.3.230"
  bool float64 = false;       // shaderFloat64
  double timestamp_period_ns = 0;
  std::uint32_t timestamp_valid_bits = 0;
  std::uint32_t max_push_constants = 0;
  std::uint32_t max_texel_buffer_elements = 0;
};

class Context {
 public:
  explicit Context(const ContextOptions& options = {});
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  const vk::raii::Instance& instance() const { return instance_; }
  const vk::raii::PhysicalDevice& physical_device() const { return physical_; }
  const vk::raii::Device& device() const { return device_; }
  vk::Queue queue() const { return *queue_; }
  std::uint32_t queue_family() const { return queue_family_; }
  const DeviceInfo& info() const { return info_; }
  // One pipeline cache for every pipeline of the context, in memory only: a driver that caches
  // compiled pipelines reuses them within the process (qtrace view recreates pipelines when the
  // method changes). It is not written to disk: lavapipe's cache holds a 32-byte header and nothing
  // else (measured with Mesa 22.3), and Mesa's own shader cache already keeps the JIT output
  // across runs (docs/architecture.md).
  const vk::raii::PipelineCache& pipeline_cache() const { return pipeline_cache_; }
  const std::vector<DeviceCandidate>& candidates() const { return candidates_; }

  // Records commands with `record`, submits them, and waits for completion.
  void submit_and_wait(const std::function<void(vk::CommandBuffer)>& record) const;
  // Waits until the device has finished all work (before resources in use are replaced).
  void wait_idle() const { device_.waitIdle(); }

  std::uint32_t memory_type(std::uint32_t type_bits, vk::MemoryPropertyFlags wanted) const;

  // Validation messages (warnings and errors) seen since creation; all are also printed to stderr.
  bool validation_enabled() const { return validation_; }
  std::vector<std::string> validation_messages() const;

 private:
  friend struct ContextAccess;
  vk::raii::Context loader_;
  vk::raii::Instance instance_{nullptr};
  vk::raii::DebugUtilsMessengerEXT messenger_{nullptr};
  vk::raii::PhysicalDevice physical_{nullptr};
  vk::raii::Device device_{nullptr};
  vk::raii::Queue queue_{nullptr};
  vk::raii::CommandPool command_pool_{nullptr};
  vk::raii::PipelineCache pipeline_cache_{nullptr};
  std::uint32_t queue_family_ = 0;
  bool validation_ = false;
  DeviceInfo info_;
  std::vector<DeviceCandidate> candidates_;

  struct Messages {
    std::mutex mutex;
    std::vector<std::string> list;
  };
  std::unique_ptr<Messages> messages_ = std::make_unique<Messages>();
  static VKAPI_ATTR VkBool32 VKAPI_CALL on_validation_message(VkDebugUtilsMessageSeverityFlagBitsEXT,
                                                               VkDebugUtilsMessageTypeFlagsEXT,
                                                               const VkDebugUtilsMessengerCallbackDataEXT*,
                                                               void*);
};

// Evaluates every physical device against qtrace's requirements without creating a device.
// Environment: QTRACE_HIDE_DEVICES=1 rejects every device (to test the no-device path).
std::vector<DeviceCandidate> list_devices();

// Preference order among usable candidates: discrete > integrated > virtual > CPU > other.
// Returns the index into `candidates`, or nullopt. `wanted` forces one index.
std::optional<std::size_t> choose_device(const std::vector<DeviceCandidate>& candidates, std::optional<int> wanted);

std::string version_string(std::uint32_t api_version);

}  // namespace qtrace::engine
