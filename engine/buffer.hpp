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

// How shaders read a TexelBuffer: as a uniform texel buffer (samplerBuffer, usamplerBuffer, with
// texelFetch) or as a read-only storage texel buffer (imageBuffer, uimageBuffer, with imageLoad).
// Mesa 22.3's lavapipe compiles a texelFetch of any format but 8-bit RGBA into a call of a separate
// function, around which the caller saves and restores its vector registers, and an imageLoad
// inline: data read in a shader's inner loop is faster as a storage texel buffer there
// (docs/pruning.md, section 5).
enum class TexelAccess { uniform, storage };

// The descriptor type of a binding that reads a texel buffer that way.
vk::DescriptorType descriptor_type(TexelAccess access);

// A device-local buffer that shaders read as a texel buffer of `format`, filled once from host data.
// Throws std::length_error when it holds more texels than the device's maxTexelBufferElements.
class TexelBuffer {
 public:
  TexelBuffer(const Context& ctx, std::span<const std::byte> data, vk::Format format, std::size_t texel_bytes,
              TexelAccess access = TexelAccess::uniform);

  vk::BufferView view() const { return *view_; }
  // The descriptor type its bindings have.
  vk::DescriptorType descriptor_type() const { return engine::descriptor_type(access_); }
  std::size_t texels() const { return texels_; }
  vk::DeviceSize bytes() const { return buffer_.size(); }

 private:
  std::size_t texels_;
  TexelAccess access_;
  Buffer buffer_;
  vk::raii::BufferView view_{nullptr};
};

}  // namespace qtrace::engine
