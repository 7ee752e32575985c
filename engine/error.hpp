#pragma once
// Errors raised by the engine. The command-line front end maps each kind to an exit code:
// NoDeviceError, NoDisplayError and ShaderCompileError are user-facing (exit 2), VulkanError is a
// failed call (exit 1).
#include <stdexcept>
#include <string>

#include <vulkan/vulkan.hpp>

namespace qtrace::engine {

// No Vulkan device qualifies (or none exists). what() lists each device and why it was rejected.
class NoDeviceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// No display to open a window on (qtrace view).
class NoDisplayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// GLSL failed to compile or link. what() names the shader file and line and holds glslang's log.
class ShaderCompileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A Vulkan call failed: what() is "<call>: <VkResult>".
class VulkanError : public std::runtime_error {
 public:
  VulkanError(const std::string& call, vk::Result result)
      : std::runtime_error(call + ": " + vk::to_string(result)), result_(result) {}
  vk::Result result() const { return result_; }

 private:
  vk::Result result_;
};

// The one-line text of a failure for the user: Vulkan-Hpp's exceptions (vk::SystemError, thrown by
// a failed call) say which call failed only in their text, so they get a prefix.
inline std::string describe_failure(const std::exception& e) {
  return (dynamic_cast<const vk::SystemError*>(&e) ? "Vulkan call failed: " : "") + std::string(e.what());
}

// Throws VulkanError unless result is eSuccess. For the few C-style calls that return a vk::Result.
inline void check(vk::Result result, const char* call) {
  if (result != vk::Result::eSuccess) throw VulkanError(call, result);
}

}  // namespace qtrace::engine
