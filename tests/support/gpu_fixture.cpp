#include "gpu_fixture.hpp"

namespace qtrace::test {

void GpuTest::SetUp() {
  engine::ContextOptions options;
  options.validation = true;  // always in tests
  ctx_ = std::make_unique<engine::Context>(options);
  ASSERT_TRUE(ctx_->validation_enabled());
}

void GpuTest::TearDown() {
  if (!ctx_) return;
  ctx_->device().waitIdle();
  auto messages = ctx_->validation_messages();
  EXPECT_TRUE(messages.empty()) << messages.size() << " validation message(s), first: " << messages.front();
  ctx_.reset();
}

}  // namespace qtrace::test
