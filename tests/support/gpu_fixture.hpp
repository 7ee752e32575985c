#pragma once
// GoogleTest fixture for tests that use the GPU: one validated Context per test, and a check at
// tear-down that the validation layer reported nothing.
#include <memory>

#include <gtest/gtest.h>

#include "engine/context.hpp"

namespace qtrace::test {

class GpuTest : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;
  engine::Context& ctx() { return *ctx_; }

 private:
  std::unique_ptr<engine::Context> ctx_;
};

}  // namespace qtrace::test
