#include "presenter.hpp"

#include <algorithm>
#include <functional>

#include "context.hpp"
#include "error.hpp"
#include "image.hpp"

namespace qtrace::engine {

Presenter::Presenter(const Context& ctx, VkSurfaceKHR surface, std::uint32_t width, std::uint32_t height)
    : ctx_(ctx), surface_(ctx.instance(), surface) {
  if (!ctx.physical_device().getSurfaceSupportKHR(ctx.queue_family(), *surface_))
    throw NoDeviceError("the device's compute queue cannot present to this window");
  pool_ = vk::raii::CommandPool(ctx.device(), vk::CommandPoolCreateInfo(vk::CommandPoolCreateFlagBits::eResetCommandBuffer,
                                                                       ctx.queue_family()));
  commands_ = vk::raii::CommandBuffers(ctx.device(), vk::CommandBufferAllocateInfo(*pool_, vk::CommandBufferLevel::ePrimary, 1));
  acquired_ = vk::raii::Semaphore(ctx.device(), vk::SemaphoreCreateInfo());
  fence_ = vk::raii::Fence(ctx.device(), vk::FenceCreateInfo());
  create_swapchain(width, height);
}

Presenter::~Presenter() { ctx_.device().waitIdle(); }

void Presenter::create_swapchain(std::uint32_t width, std::uint32_t height) {
  const auto& pd = ctx_.physical_device();
  const auto caps = pd.getSurfaceCapabilitiesKHR(*surface_);
  const auto formats = pd.getSurfaceFormatsKHR(*surface_);
  const bool has_unorm = std::any_of(formats.begin(), formats.end(), [](const vk::SurfaceFormatKHR& f) {
    return f.format == vk::Format::eB8G8R8A8Unorm;
  });
  const vk::SurfaceFormatKHR format = has_unorm ? vk::SurfaceFormatKHR(vk::Format::eB8G8R8A8Unorm, vk::ColorSpaceKHR::eSrgbNonlinear)
                                                : formats.front();
  extent_ = caps.currentExtent.width != UINT32_MAX ? caps.currentExtent : vk::Extent2D(width, height);
  std::uint32_t count = caps.minImageCount + 1;
  if (caps.maxImageCount > 0) count = std::min(count, caps.maxImageCount);
  vk::SwapchainCreateInfoKHR info({}, *surface_, count, format.format, format.colorSpace, extent_, 1,
                                  vk::ImageUsageFlagBits::eTransferDst, vk::SharingMode::eExclusive, {},
                                  caps.currentTransform, vk::CompositeAlphaFlagBitsKHR::eOpaque, vk::PresentModeKHR::eFifo,
                                  VK_TRUE, *swapchain_);
  swapchain_ = vk::raii::SwapchainKHR(ctx_.device(), info);
  images_ = swapchain_.getImages();
  rendered_.clear();
  for (std::size_t i = 0; i < images_.size(); ++i) rendered_.emplace_back(ctx_.device(), vk::SemaphoreCreateInfo());
}

void Presenter::resize(std::uint32_t width, std::uint32_t height) {
  ctx_.device().waitIdle();
  create_swapchain(width, height);
}

bool Presenter::present(const Image& image, const std::function<void(vk::CommandBuffer)>& record) {
  std::uint32_t index = 0;
  try {
    auto [result, i] = swapchain_.acquireNextImage(UINT64_MAX, *acquired_, nullptr);
    if (result == vk::Result::eSuboptimalKHR) return false;
    index = i;
  } catch (const vk::OutOfDateKHRError&) {
    return false;
  }
  vk::CommandBuffer cb = *commands_[0];
  cb.reset();
  cb.begin(vk::CommandBufferBeginInfo(vk::CommandBufferUsageFlagBits::eOneTimeSubmit));
  record(cb);
  const vk::ImageSubresourceRange range(vk::ImageAspectFlagBits::eColor, 0, 1, 0, 1);
  vk::ImageMemoryBarrier to_dst({}, vk::AccessFlagBits::eTransferWrite, vk::ImageLayout::eUndefined,
                                vk::ImageLayout::eTransferDstOptimal, VK_QUEUE_FAMILY_IGNORED, VK_QUEUE_FAMILY_IGNORED,
                                images_[index], range);
  vk::ImageMemoryBarrier src_ready(vk::AccessFlagBits::eShaderWrite, vk::AccessFlagBits::eTransferRead,
                                   vk::ImageLayout::eGeneral, vk::ImageLayout::eTransferSrcOptimal, VK_QUEUE_FAMILY_IGNORED,
                                   VK_QUEUE_FAMILY_IGNORED, image.handle(), range);
  cb.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader | vk::PipelineStageFlagBits::eTopOfPipe,
                     vk::PipelineStageFlagBits::eTransfer, {}, {}, {}, {to_dst, src_ready});
  const auto& d = image.desc();
  vk::ImageBlit blit({vk::ImageAspectFlagBits::eColor, 0, 0, 1},
                     {vk::Offset3D(0, 0, 0), vk::Offset3D(int(d.width), int(d.height), 1)},
                     {vk::ImageAspectFlagBits::eColor, 0, 0, 1},
                     {vk::Offset3D(0, 0, 0), vk::Offset3D(int(extent_.width), int(extent_.height), 1)});
  cb.blitImage(image.handle(), vk::ImageLayout::eTransferSrcOptimal, images_[index], vk::ImageLayout::eTransferDstOptimal, blit,
               vk::Filter::eNearest);
  vk::ImageMemoryBarrier to_present(vk::AccessFlagBits::eTransferWrite, {}, vk::ImageLayout::eTransferDstOptimal,
                                    vk::ImageLayout::ePresentSrcKHR, VK_QUEUE_FAMILY_IGNORED, VK_QUEUE_FAMILY_IGNORED,
                                    images_[index], range);
  vk::ImageMemoryBarrier back_to_compute(vk::AccessFlagBits::eTransferRead, vk::AccessFlagBits::eShaderWrite,
                                         vk::ImageLayout::eTransferSrcOptimal, vk::ImageLayout::eGeneral, VK_QUEUE_FAMILY_IGNORED,
                                         VK_QUEUE_FAMILY_IGNORED, image.handle(), range);
  cb.pipelineBarrier(vk::PipelineStageFlagBits::eTransfer,
                     vk::PipelineStageFlagBits::eBottomOfPipe | vk::PipelineStageFlagBits::eComputeShader, {}, {}, {},
                     {to_present, back_to_compute});
  cb.end();

  const vk::PipelineStageFlags wait_stage = vk::PipelineStageFlagBits::eTransfer;
  vk::SubmitInfo submit(*acquired_, wait_stage, cb, *rendered_[index]);
  ctx_.queue().submit(submit, *fence_);
  check(ctx_.device().waitForFences(*fence_, VK_TRUE, UINT64_MAX), "vkWaitForFences");
  ctx_.device().resetFences(*fence_);
  vk::PresentInfoKHR present(*rendered_[index], *swapchain_, index);
  try {
    const vk::Result r = ctx_.queue().presentKHR(present);
    return r == vk::Result::eSuccess;
  } catch (const vk::OutOfDateKHRError&) {
    return false;
  }
}

}  // namespace qtrace::engine
