#include "pipeline.hpp"

#include <bit>
#include <chrono>
#include <map>
#include <stdexcept>

#include "buffer.hpp"
#include "context.hpp"
#include "image.hpp"

namespace qtrace::engine {

SpecConstant spec_float(std::uint32_t id, float value) { return {id, std::bit_cast<std::uint32_t>(value)}; }
SpecConstant spec_uint(std::uint32_t id, std::uint32_t value) { return {id, value}; }

ComputePipeline::ComputePipeline(const Context& ctx, std::span<const std::uint32_t> spirv, const PipelineDesc& desc,
                                 const PipelineVariants& variants)
    : ctx_(&ctx), desc_(desc) {
  const auto& dev = ctx.device();
  module_ = vk::raii::ShaderModule(dev, vk::ShaderModuleCreateInfo({}, spirv.size_bytes(), spirv.data()));

  std::vector<vk::DescriptorSetLayoutBinding> bindings;
  std::map<vk::DescriptorType, std::uint32_t> counts;
  for (const auto& b : desc.bindings) {
    bindings.emplace_back(b.binding, b.type, 1, vk::ShaderStageFlagBits::eCompute);
    counts[b.type]++;
  }
  set_layout_ = vk::raii::DescriptorSetLayout(dev, vk::DescriptorSetLayoutCreateInfo({}, bindings));

  vk::PushConstantRange range(vk::ShaderStageFlagBits::eCompute, 0, desc.push_constant_size);
  vk::PipelineLayoutCreateInfo layout_info({}, *set_layout_);
  if (desc.push_constant_size > 0) layout_info.setPushConstantRanges(range);
  layout_ = vk::raii::PipelineLayout(dev, layout_info);

  std::vector<std::vector<SpecConstant>> specializations{desc.spec_constants};
  for (const auto& v : variants) {
    specializations.push_back(desc.spec_constants);
    specializations.back().insert(specializations.back().end(), v.begin(), v.end());
  }
  for (const auto& constants : specializations) {
    std::vector<vk::SpecializationMapEntry> entries;
    std::vector<std::uint32_t> values;
    for (const auto& s : constants) {
      entries.emplace_back(s.id, static_cast<std::uint32_t>(values.size() * 4), 4);
      values.push_back(s.bits);
    }
    vk::SpecializationInfo spec(entries, vk::ArrayProxyNoTemporaries<const std::uint32_t>(values));
    vk::PipelineShaderStageCreateInfo stage({}, vk::ShaderStageFlagBits::eCompute, *module_, "main",
                                            entries.empty() ? nullptr : &spec);
    const auto start = std::chrono::steady_clock::now();
    pipelines_.emplace_back(dev, ctx.pipeline_cache(), vk::ComputePipelineCreateInfo({}, stage, *layout_));
    creation_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }

  // Each pipeline owns the one descriptor set it is used with, from a pool sized for exactly that
  // set: pipelines are created once per render (not per frame), so a shared pool with a free list
  // would buy nothing and tie every pipeline's lifetime to one allocator.
  if (!bindings.empty()) {
    std::vector<vk::DescriptorPoolSize> sizes;
    for (const auto& [type, n] : counts) sizes.emplace_back(type, n);
    pool_ = vk::raii::DescriptorPool(
        dev, vk::DescriptorPoolCreateInfo(vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet, 1, sizes));
    vk::raii::DescriptorSets sets(dev, vk::DescriptorSetAllocateInfo(*pool_, *set_layout_));
    set_ = std::move(sets[0]);
  }
}

void ComputePipeline::set_storage_image(std::uint32_t binding, const Image& image) {
  vk::DescriptorImageInfo info({}, image.view(), vk::ImageLayout::eGeneral);
  ctx_->device().updateDescriptorSets(vk::WriteDescriptorSet(*set_, binding, 0, vk::DescriptorType::eStorageImage, info), {});
}

void ComputePipeline::set_sampled_image(std::uint32_t binding, const Image& image, vk::Sampler sampler) {
  vk::DescriptorImageInfo info(sampler, image.view(), vk::ImageLayout::eGeneral);
  ctx_->device().updateDescriptorSets(
      vk::WriteDescriptorSet(*set_, binding, 0, vk::DescriptorType::eCombinedImageSampler, info), {});
}

void ComputePipeline::set_storage_buffer(std::uint32_t binding, const Buffer& buffer) {
  vk::DescriptorBufferInfo info(buffer.handle(), 0, VK_WHOLE_SIZE);
  ctx_->device().updateDescriptorSets(
      vk::WriteDescriptorSet(*set_, binding, 0, vk::DescriptorType::eStorageBuffer, {}, info), {});
}

void ComputePipeline::set_uniform_buffer(std::uint32_t binding, const Buffer& buffer) {
  vk::DescriptorBufferInfo info(buffer.handle(), 0, VK_WHOLE_SIZE);
  ctx_->device().updateDescriptorSets(
      vk::WriteDescriptorSet(*set_, binding, 0, vk::DescriptorType::eUniformBuffer, {}, info), {});
}

void ComputePipeline::set_texel_buffer(std::uint32_t binding, const TexelBuffer& buffer) {
  const vk::BufferView view = buffer.view();
  ctx_->device().updateDescriptorSets(vk::WriteDescriptorSet(*set_, binding, 0, buffer.descriptor_type(), {}, {}, view), {});
}

void ComputePipeline::bind(vk::CommandBuffer cb, std::span<const std::byte> push, std::size_t variant) const {
  if (variant >= pipelines_.size())
    throw std::invalid_argument("ComputePipeline::dispatch: no variant " + std::to_string(variant));
  if (push.size() != desc_.push_constant_size)
    throw std::invalid_argument("ComputePipeline::dispatch: push constant size " + std::to_string(push.size()) +
                                " != " + std::to_string(desc_.push_constant_size));
  cb.bindPipeline(vk::PipelineBindPoint::eCompute, *pipelines_[variant]);
  if (*set_) cb.bindDescriptorSets(vk::PipelineBindPoint::eCompute, *layout_, 0, *set_, {});
  if (!push.empty()) cb.pushConstants(*layout_, vk::ShaderStageFlagBits::eCompute, 0, push.size(), push.data());
}

void ComputePipeline::dispatch(vk::CommandBuffer cb, std::uint32_t gx, std::uint32_t gy, std::uint32_t gz,
                               std::span<const std::byte> push, std::size_t variant) const {
  bind(cb, push, variant);
  cb.dispatch(gx, gy, gz);
}

void ComputePipeline::dispatch_indirect(vk::CommandBuffer cb, const Buffer& args, vk::DeviceSize offset,
                                        std::span<const std::byte> push, std::size_t variant) const {
  bind(cb, push, variant);
  cb.dispatchIndirect(args.handle(), offset);
}

}  // namespace qtrace::engine
