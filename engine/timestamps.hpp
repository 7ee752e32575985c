#pragma once
// GPU timestamps: bracket passes inside a command buffer and read back milliseconds.
#include <cstdint>
#include <vector>

#include <vulkan/vulkan_raii.hpp>

namespace qtrace::engine {

class Context;

// Milliseconds between two raw timestamps. Only the low `valid_bits` bits of a timestamp are
// meaningful, so the difference is taken modulo 2^valid_bits (a counter that wrapped between the
// two stamps still gives the right interval). period_ns is VkPhysicalDeviceLimits::timestampPeriod.
double timestamp_delta_ms(std::uint64_t begin, std::uint64_t end, double period_ns, std::uint32_t valid_bits);

class TimestampQueries {
 public:
  TimestampQueries(const Context& ctx, std::uint32_t count);

  // Records a reset of every query (call once per command buffer, before the first stamp).
  void reset(vk::CommandBuffer cb) const;
  // Records a timestamp after all previously submitted work has completed.
  void stamp(vk::CommandBuffer cb, std::uint32_t index) const;
  // Waits for and returns the raw values.
  std::vector<std::uint64_t> read() const;
  // Milliseconds between stamps `begin` and `end` of the last read() (reads if needed).
  double ms(std::uint32_t begin, std::uint32_t end) const;

 private:
  const Context* ctx_;
  std::uint32_t count_;
  vk::raii::QueryPool pool_{nullptr};
};

}  // namespace qtrace::engine
