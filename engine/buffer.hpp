#pragma once
// A Vulkan buffer with its own memory: device-local for GPU data, host-visible for staging.
#include <cstddef>
#include <span>
#include <vector>

#include <vulkan/vulkan_raii.hpp>

#include "bytes.hpp"

namespace qtrace::engine {

class Context;

enum class MemoryKind { device_local, host_visible };

class Buffer {
 public:
  Buffer(const Context& ctx, vk::DeviceSize size, vk::BufferUsageFlags usage, MemoryKind kind);

  vk::Buffer handle() const { return *buffer_; }
  vk::DeviceSize size() const { return size_; }

  // Host-visible buffers only: direct access to the mapped memory.
  std::byte* mapped() const { return mapped_; }

  // Copies host data in / out. Device-local buffers go through a temporary staging buffer.
  void upload(std::span<const std::byte> data);
  std::vector<std::byte> download() const;

  template <class T>
  void upload_values(std::span<const T> values) {
    upload(std::as_bytes(values));
  }
  template <class T>
  std::vector<T> download_as() const {
    return bytes_as<T>(download());
  }

 private:
  const Context* ctx_;
  vk::DeviceSize size_;
  MemoryKind kind_;
  vk::raii::Buffer buffer_{nullptr};
  vk::raii::DeviceMemory memory_{nullptr};
  std::byte* mapped_ = nullptr;
};

}  // namespace qtrace::engine
