#pragma once
// 2D and 3D storage images. An Image lives in VK_IMAGE_LAYOUT_GENERAL between operations, so compute
// passes can read and write it; upload/download move it through the transfer layouts and back.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <vulkan/vulkan_raii.hpp>

#include "bytes.hpp"

namespace qtrace::engine {

class Context;

struct ImageDesc {
  std::uint32_t width = 1, height = 1, depth = 1;  // depth > 1 makes a 3D image
  vk::Format format = vk::Format::eR32G32B32A32Sfloat;
  bool sampled = false;  // also usable as a sampled image (linear filtering of the 3D field)
  bool three_d = false;  // force a 3D image even at depth 1
};

// Bytes per texel of the formats qtrace uses (rgba32f, r32f, r32ui, rgba8).
std::size_t texel_size(vk::Format format);

class Image {
 public:
  Image(const Context& ctx, const ImageDesc& desc);

  vk::Image handle() const { return *image_; }
  vk::ImageView view() const { return *view_; }
  const ImageDesc& desc() const { return desc_; }
  std::size_t byte_size() const;

  // Tightly packed texels, row by row, slice by slice.
  void upload(std::span<const std::byte> texels);
  std::vector<std::byte> download() const;

  // Records a fill of every texel with `value` (vkCmdClearColorImage in the GENERAL layout), after
  // the compute passes recorded before it and before those recorded after it.
  void record_fill(vk::CommandBuffer cb, const std::array<float, 4>& value) const;

  template <class T>
  std::vector<T> download_as() const {
    return bytes_as<T>(download());
  }

 private:
  const Context* ctx_;
  ImageDesc desc_;
  vk::raii::Image image_{nullptr};
  vk::raii::DeviceMemory memory_{nullptr};
  vk::raii::ImageView view_{nullptr};
};

// A full memory barrier between two compute dispatches (writes before -> reads and writes after).
void compute_barrier(vk::CommandBuffer cb);
// Compute reads and writes before -> transfer reads and writes (copies, fills) after.
void compute_to_transfer_barrier(vk::CommandBuffer cb);
// Transfer writes (vkCmdUpdateBuffer, copies) before -> compute reads and writes after.
void transfer_to_compute_barrier(vk::CommandBuffer cb);
// Compute writes before -> indirect dispatch arguments and compute reads and writes after.
void compute_to_indirect_barrier(vk::CommandBuffer cb);

}  // namespace qtrace::engine
