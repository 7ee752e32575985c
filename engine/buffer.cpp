#include "buffer.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "context.hpp"
#include "image.hpp"

namespace qtrace::engine {

Buffer::Buffer(const Context& ctx, vk::DeviceSize size, vk::BufferUsageFlags usage, MemoryKind kind)
    : ctx_(&ctx), size_(size), kind_(kind) {
  usage |= vk::BufferUsageFlagBits::eTransferSrc | vk::BufferUsageFlagBits::eTransferDst;
  buffer_ = vk::raii::Buffer(ctx.device(), vk::BufferCreateInfo({}, size, usage, vk::SharingMode::eExclusive));
  auto req = buffer_.getMemoryRequirements();
  const auto flags = kind == MemoryKind::host_visible
                         ? vk::MemoryPropertyFlagBits::eHostVisible | vk::MemoryPropertyFlagBits::eHostCoherent
                         : vk::MemoryPropertyFlagBits::eDeviceLocal;
  memory_ = vk::raii::DeviceMemory(ctx.device(), vk::MemoryAllocateInfo(req.size, ctx.memory_type(req.memoryTypeBits, flags)));
  buffer_.bindMemory(*memory_, 0);
  if (kind == MemoryKind::host_visible) mapped_ = static_cast<std::byte*>(memory_.mapMemory(0, size));
}

void Buffer::upload(std::span<const std::byte> data) {
  if (data.size() > size_) throw std::length_error("Buffer::upload: data larger than the buffer");
  if (mapped_) {
    std::memcpy(mapped_, data.data(), data.size());
    return;
  }
  Buffer staging(*ctx_, data.size(), {}, MemoryKind::host_visible);
  std::memcpy(staging.mapped(), data.data(), data.size());
  ctx_->submit_and_wait([&](vk::CommandBuffer cb) {
    cb.copyBuffer(staging.handle(), *buffer_, vk::BufferCopy(0, 0, data.size()));
  });
}

std::vector<std::byte> Buffer::download() const {
  std::vector<std::byte> out(size_);
  if (mapped_) {
    std::memcpy(out.data(), mapped_, size_);
    return out;
  }
  Buffer staging(*ctx_, size_, {}, MemoryKind::host_visible);
  ctx_->submit_and_wait([&](vk::CommandBuffer cb) {
    compute_to_transfer_barrier(cb);
    cb.copyBuffer(*buffer_, staging.handle(), vk::BufferCopy(0, 0, size_));
  });
  std::memcpy(out.data(), staging.mapped(), size_);
  return out;
}

namespace {
std::size_t checked_texels(const Context& ctx, std::size_t bytes, std::size_t texel_bytes) {
  const std::size_t texels = bytes / texel_bytes;
  if (texels > ctx.info().max_texel_buffer_elements)
    throw std::length_error("texel buffer of " + std::to_string(texels) + " texels exceeds the device's maxTexelBufferElements (" +
                            std::to_string(ctx.info().max_texel_buffer_elements) + ")");
  return texels;
}
}  // namespace

TexelBuffer::TexelBuffer(const Context& ctx, std::span<const std::byte> data, vk::Format format, std::size_t texel_bytes,
                         TexelAccess access)
    : texels_(checked_texels(ctx, data.size(), texel_bytes)),
      access_(access),
      buffer_(ctx, std::max<std::size_t>(data.size(), texel_bytes),
              access == TexelAccess::storage ? vk::BufferUsageFlagBits::eStorageTexelBuffer
                                             : vk::BufferUsageFlagBits::eUniformTexelBuffer,
              MemoryKind::device_local) {
  if (!data.empty()) buffer_.upload(data);
  view_ = vk::raii::BufferView(ctx.device(), vk::BufferViewCreateInfo({}, buffer_.handle(), format, 0, VK_WHOLE_SIZE));
}

vk::DescriptorType descriptor_type(TexelAccess access) {
  return access == TexelAccess::storage ? vk::DescriptorType::eStorageTexelBuffer : vk::DescriptorType::eUniformTexelBuffer;
}

}  // namespace qtrace::engine
