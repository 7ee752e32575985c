#include "image.hpp"

#include <cstring>
#include <stdexcept>

#include "buffer.hpp"
#include "context.hpp"

namespace qtrace::engine {
namespace {

constexpr vk::ImageSubresourceRange kColorRange(vk::ImageAspectFlagBits::eColor, 0, 1, 0, 1);

void transition(vk::CommandBuffer cb, vk::Image image, vk::ImageLayout from, vk::ImageLayout to,
                vk::AccessFlags src_access, vk::AccessFlags dst_access, vk::PipelineStageFlags src_stage,
                vk::PipelineStageFlags dst_stage) {
  vk::ImageMemoryBarrier barrier(src_access, dst_access, from, to, VK_QUEUE_FAMILY_IGNORED, VK_QUEUE_FAMILY_IGNORED,
                                 image, kColorRange);
  cb.pipelineBarrier(src_stage, dst_stage, {}, {}, {}, barrier);
}

}  // namespace

std::size_t texel_size(vk::Format format) {
  switch (format) {
    case vk::Format::eR32G32B32A32Sfloat: return 16;
    case vk::Format::eR32Sfloat:
    case vk::Format::eR32Uint:
    case vk::Format::eR8G8B8A8Unorm: return 4;
    default: throw std::invalid_argument("texel_size: unsupported format " + vk::to_string(format));
  }
}

Image::Image(const Context& ctx, const ImageDesc& desc) : ctx_(&ctx), desc_(desc) {
  const bool is3d = desc.three_d || desc.depth > 1;
  desc_.three_d = is3d;
  vk::ImageUsageFlags usage =
      vk::ImageUsageFlagBits::eStorage | vk::ImageUsageFlagBits::eTransferSrc | vk::ImageUsageFlagBits::eTransferDst;
  if (desc.sampled) usage |= vk::ImageUsageFlagBits::eSampled;
  vk::ImageCreateInfo info({}, is3d ? vk::ImageType::e3D : vk::ImageType::e2D, desc.format,
                           vk::Extent3D(desc.width, desc.height, desc.depth), 1, 1, vk::SampleCountFlagBits::e1,
                           vk::ImageTiling::eOptimal, usage, vk::SharingMode::eExclusive, {}, vk::ImageLayout::eUndefined);
  image_ = vk::raii::Image(ctx.device(), info);
  auto req = image_.getMemoryRequirements();
  memory_ = vk::raii::DeviceMemory(
      ctx.device(),
      vk::MemoryAllocateInfo(req.size, ctx.memory_type(req.memoryTypeBits, vk::MemoryPropertyFlagBits::eDeviceLocal)));
  image_.bindMemory(*memory_, 0);
  view_ = vk::raii::ImageView(ctx.device(), vk::ImageViewCreateInfo({}, *image_, is3d ? vk::ImageViewType::e3D : vk::ImageViewType::e2D,
                                                                    desc.format, {}, kColorRange));
  ctx.submit_and_wait([&](vk::CommandBuffer cb) {
    transition(cb, *image_, vk::ImageLayout::eUndefined, vk::ImageLayout::eGeneral, {},
               vk::AccessFlagBits::eShaderRead | vk::AccessFlagBits::eShaderWrite, vk::PipelineStageFlagBits::eTopOfPipe,
               vk::PipelineStageFlagBits::eComputeShader);
  });
}

std::size_t Image::byte_size() const {
  return std::size_t(desc_.width) * desc_.height * desc_.depth * texel_size(desc_.format);
}

void Image::upload(std::span<const std::byte> texels) {
  if (texels.size() != byte_size()) throw std::length_error("Image::upload: wrong texel data size");
  Buffer staging(*ctx_, texels.size(), {}, MemoryKind::host_visible);
  std::memcpy(staging.mapped(), texels.data(), texels.size());
  ctx_->submit_and_wait([&](vk::CommandBuffer cb) {
    transition(cb, *image_, vk::ImageLayout::eGeneral, vk::ImageLayout::eTransferDstOptimal,
               vk::AccessFlagBits::eShaderRead | vk::AccessFlagBits::eShaderWrite, vk::AccessFlagBits::eTransferWrite,
               vk::PipelineStageFlagBits::eComputeShader, vk::PipelineStageFlagBits::eTransfer);
    vk::BufferImageCopy region(0, 0, 0, {vk::ImageAspectFlagBits::eColor, 0, 0, 1}, {0, 0, 0},
                               {desc_.width, desc_.height, desc_.depth});
    cb.copyBufferToImage(staging.handle(), *image_, vk::ImageLayout::eTransferDstOptimal, region);
    transition(cb, *image_, vk::ImageLayout::eTransferDstOptimal, vk::ImageLayout::eGeneral,
               vk::AccessFlagBits::eTransferWrite, vk::AccessFlagBits::eShaderRead | vk::AccessFlagBits::eShaderWrite,
               vk::PipelineStageFlagBits::eTransfer, vk::PipelineStageFlagBits::eComputeShader);
  });
}

std::vector<std::byte> Image::download() const {
  Buffer staging(*ctx_, byte_size(), {}, MemoryKind::host_visible);
  ctx_->submit_and_wait([&](vk::CommandBuffer cb) {
    transition(cb, *image_, vk::ImageLayout::eGeneral, vk::ImageLayout::eTransferSrcOptimal,
               vk::AccessFlagBits::eShaderWrite, vk::AccessFlagBits::eTransferRead,
               vk::PipelineStageFlagBits::eComputeShader, vk::PipelineStageFlagBits::eTransfer);
    vk::BufferImageCopy region(0, 0, 0, {vk::ImageAspectFlagBits::eColor, 0, 0, 1}, {0, 0, 0},
                               {desc_.width, desc_.height, desc_.depth});
    cb.copyImageToBuffer(*image_, vk::ImageLayout::eTransferSrcOptimal, staging.handle(), region);
    transition(cb, *image_, vk::ImageLayout::eTransferSrcOptimal, vk::ImageLayout::eGeneral,
               vk::AccessFlagBits::eTransferRead, vk::AccessFlagBits::eShaderRead | vk::AccessFlagBits::eShaderWrite,
               vk::PipelineStageFlagBits::eTransfer, vk::PipelineStageFlagBits::eComputeShader);
  });
  std::vector<std::byte> out(byte_size());
  std::memcpy(out.data(), staging.mapped(), out.size());
  return out;
}

void Image::record_fill(vk::CommandBuffer cb, const std::array<float, 4>& value) const {
  compute_to_transfer_barrier(cb);
  cb.clearColorImage(*image_, vk::ImageLayout::eGeneral, vk::ClearColorValue(value), kColorRange);
  transfer_to_compute_barrier(cb);
}

void compute_barrier(vk::CommandBuffer cb) {
  vk::MemoryBarrier barrier(vk::AccessFlagBits::eShaderWrite | vk::AccessFlagBits::eShaderRead,
                            vk::AccessFlagBits::eShaderRead | vk::AccessFlagBits::eShaderWrite);
  cb.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader, vk::PipelineStageFlagBits::eComputeShader, {}, barrier,
                     {}, {});
}

void compute_to_transfer_barrier(vk::CommandBuffer cb) {
  vk::MemoryBarrier barrier(vk::AccessFlagBits::eShaderWrite | vk::AccessFlagBits::eShaderRead,
                            vk::AccessFlagBits::eTransferRead | vk::AccessFlagBits::eTransferWrite);
  cb.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader, vk::PipelineStageFlagBits::eTransfer, {}, barrier, {},
                     {});
}

void transfer_to_compute_barrier(vk::CommandBuffer cb) {
  vk::MemoryBarrier barrier(vk::AccessFlagBits::eTransferWrite,
                            vk::AccessFlagBits::eShaderRead | vk::AccessFlagBits::eShaderWrite);
  cb.pipelineBarrier(vk::PipelineStageFlagBits::eTransfer, vk::PipelineStageFlagBits::eComputeShader, {}, barrier, {},
                     {});
}

void compute_to_indirect_barrier(vk::CommandBuffer cb) {
  vk::MemoryBarrier barrier(
      vk::AccessFlagBits::eShaderWrite | vk::AccessFlagBits::eShaderRead,
      vk::AccessFlagBits::eIndirectCommandRead | vk::AccessFlagBits::eShaderRead | vk::AccessFlagBits::eShaderWrite);
  cb.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader,
                     vk::PipelineStageFlagBits::eDrawIndirect | vk::PipelineStageFlagBits::eComputeShader, {}, barrier,
                     {}, {});
}

}  // namespace qtrace::engine
