#pragma once
// A compute pipeline built from SPIR-V, with its descriptor set layout, one descriptor set,
// push constants and specialization constants; optionally more than one specialization of the shader
// (variants), which share the layout, the set and the push constants.
#include <cstdint>
#include <span>
#include <vector>

#include <vulkan/vulkan_raii.hpp>

namespace qtrace::engine {

class Context;
class Buffer;
class Image;
class TexelBuffer;

struct Binding {
  std::uint32_t binding;
  vk::DescriptorType type;  // eStorageImage, eStorageBuffer, eUniformBuffer, eUniformTexelBuffer, eStorageTexelBuffer,
                            // eCombinedImageSampler
};

struct SpecConstant {
  std::uint32_t id;
  std::uint32_t bits;  // the 4-byte value (use spec_float / spec_uint)
};
SpecConstant spec_float(std::uint32_t id, float value);
SpecConstant spec_uint(std::uint32_t id, std::uint32_t value);

struct PipelineDesc {
  std::vector<Binding> bindings;
  std::uint32_t push_constant_size = 0;
  std::vector<SpecConstant> spec_constants;
};

// More specializations of one shader: each entry is one more pipeline (variant 1, 2, ...) with
// desc.spec_constants plus its own; variant 0 has desc.spec_constants alone.
using PipelineVariants = std::vector<std::vector<SpecConstant>>;

class ComputePipeline {
 public:
  ComputePipeline(const Context& ctx, std::span<const std::uint32_t> spirv, const PipelineDesc& desc,
                  const PipelineVariants& variants = {});

  // Point a binding at a resource. Images are used in VK_IMAGE_LAYOUT_GENERAL.
  void set_storage_image(std::uint32_t binding, const Image& image);
  void set_sampled_image(std::uint32_t binding, const Image& image, vk::Sampler sampler);
  void set_storage_buffer(std::uint32_t binding, const Buffer& buffer);
  void set_uniform_buffer(std::uint32_t binding, const Buffer& buffer);
  // As the buffer says it is read (TexelBuffer::descriptor_type).
  void set_texel_buffer(std::uint32_t binding, const TexelBuffer& buffer);

  // Binds the pipeline (its `variant`) and its set, pushes `push` (size must match), and dispatches.
  void dispatch(vk::CommandBuffer cb, std::uint32_t groups_x, std::uint32_t groups_y, std::uint32_t groups_z,
                std::span<const std::byte> push = {}, std::size_t variant = 0) const;

  // The same, with the work-group counts read by the device from `args` at `offset`
  // (VkDispatchIndirectCommand: three uint32; the buffer needs eIndirectBuffer usage).
  void dispatch_indirect(vk::CommandBuffer cb, const Buffer& args, vk::DeviceSize offset,
                         std::span<const std::byte> push = {}, std::size_t variant = 0) const;

  // Host time of vkCreateComputePipelines, all variants (lavapipe JITs later, at the first dispatch).
  double creation_ms() const { return creation_ms_; }

 private:
  const Context* ctx_;
  PipelineDesc desc_;
  vk::raii::ShaderModule module_{nullptr};
  vk::raii::DescriptorSetLayout set_layout_{nullptr};
  vk::raii::PipelineLayout layout_{nullptr};
  std::vector<vk::raii::Pipeline> pipelines_;  // variant 0, then one per PipelineVariants entry
  vk::raii::DescriptorPool pool_{nullptr};
  vk::raii::DescriptorSet set_{nullptr};
  double creation_ms_ = 0;

  void bind(vk::CommandBuffer cb, std::span<const std::byte> push, std::size_t variant) const;
};

}  // namespace qtrace::engine
