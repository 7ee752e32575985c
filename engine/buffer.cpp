#include "buffer.hpp"

#include <stdexcept>

#include "context.hpp"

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
    vk::MemoryBarrier barrier(vk::AccessFlagBits::eShaderWrite, vk::AccessFlagBits::eTransferRead);
    cb.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader, vk::PipelineStageFlagBits::eTransfer, {}, barrier, {}, {});
    cb.copyBuffer(*buffer_, staging.handle(), vk::BufferCopy(0, 0, size_));
  });
  std::memcpy(out.data(), staging.mapped(), size_);
  return out;
}

}  // namespace qtrace::engine
