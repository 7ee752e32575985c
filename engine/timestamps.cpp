#include "timestamps.hpp"

#include "context.hpp"
#include "error.hpp"

namespace qtrace::engine {

double timestamp_delta_ms(std::uint64_t begin, std::uint64_t end, double period_ns, std::uint32_t valid_bits) {
  const std::uint64_t mask = valid_bits >= 64 ? ~std::uint64_t(0) : ((std::uint64_t(1) << valid_bits) - 1);
  const std::uint64_t ticks = ((end & mask) - (begin & mask)) & mask;
  return static_cast<double>(ticks) * period_ns * 1e-6;
}

TimestampQueries::TimestampQueries(const Context& ctx, std::uint32_t count) : ctx_(&ctx), count_(count) {
  pool_ = vk::raii::QueryPool(ctx.device(), vk::QueryPoolCreateInfo({}, vk::QueryType::eTimestamp, count));
}

void TimestampQueries::reset(vk::CommandBuffer cb) const { cb.resetQueryPool(*pool_, 0, count_); }

void TimestampQueries::stamp(vk::CommandBuffer cb, std::uint32_t index) const {
  cb.writeTimestamp(vk::PipelineStageFlagBits::eBottomOfPipe, *pool_, index);
}

std::vector<std::uint64_t> TimestampQueries::read() const {
  auto [result, values] = pool_.getResults<std::uint64_t>(0, count_, count_ * sizeof(std::uint64_t), sizeof(std::uint64_t),
                                                          vk::QueryResultFlagBits::e64 | vk::QueryResultFlagBits::eWait);
  check(result, "vkGetQueryPoolResults");
  return values;
}

double TimestampQueries::ms(std::uint32_t begin, std::uint32_t end) const {
  auto values = read();
  return timestamp_delta_ms(values.at(begin), values.at(end), ctx_->info().timestamp_period_ns,
                            ctx_->info().timestamp_valid_bits);
}

}  // namespace qtrace::engine
