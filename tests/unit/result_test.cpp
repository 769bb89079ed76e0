// SPDX-License-Identifier: Apache-2.0
// media::Result<T> (media/errors.h): the accessors of a value (operator*, operator->, value(),
// has_value()), the form of a call that returns nothing (Result<void>), and the VkResult an
// Error keeps.  No device: the type alone.
#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "media/errors.h"

namespace media {
namespace {

struct Box {
  int n = 0;
  int twice() const { return 2 * n; }
};

Result<Box> make_box(int n) {
  if (n < 0) return Error{ErrorCode::invalid_data, "n: " + std::to_string(n) + " must be >= 0"};
  return Box{n};
}

// A call that returns nothing: success is `return {};`.
Result<void> check_even(int n) {
  if (n % 2 != 0) return Error{ErrorCode::invalid_data, "n: " + std::to_string(n) + " must be even"};
  return {};
}

// What a caller of a Result<void> function writes to pass its error on.
Result<Box> even_box(int n) {
  if (Result<void> r = check_even(n); !r) return r.error();
  return make_box(n);
}

TEST(Result, ValueAccessors) {
  Result<Box> r = make_box(21);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r.ok());
  EXPECT_TRUE(bool(r));
  EXPECT_EQ((*r).n, 21);
  EXPECT_EQ(r->twice(), 42);
  r->n = 5;  // non-const access writes through
  EXPECT_EQ(r.value().n, 5);
  const Result<Box>& c = r;
  EXPECT_EQ(c->twice(), 10);
  EXPECT_EQ((*c).n, 5);
}

TEST(Result, MoveOnlyValueMovesOut) {
  Result<std::unique_ptr<int>> r(std::make_unique<int>(7));
  EXPECT_EQ(**r, 7);
  std::unique_ptr<int> p = *std::move(r);
  ASSERT_TRUE(p);
  EXPECT_EQ(*p, 7);
}

TEST(Result, ErrorAccessorsThrowTheMessage) {
  Result<Box> r = make_box(-3);
  EXPECT_FALSE(r.has_value());
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::invalid_data);
  EXPECT_EQ(r.error().message, "n: -3 must be >= 0");
  EXPECT_THROW((void)r.value(), std::runtime_error);
  EXPECT_THROW((void)*r, std::runtime_error);
  EXPECT_THROW((void)r->n, std::runtime_error);
  try {
    (void)r->twice();
    FAIL() << "operator-> of an error must throw";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "n: -3 must be >= 0");
  }
}

TEST(Result, VoidForm) {
  static_assert(std::is_same_v<Result<void>::value_type, void>);
  const Result<void> ok = check_even(4);
  EXPECT_TRUE(ok.ok());
  EXPECT_TRUE(ok.has_value());
  EXPECT_TRUE(bool(ok));
  EXPECT_NO_THROW(ok.value());
  const Result<void> bad = check_even(3);
  EXPECT_FALSE(bad.has_value());
  EXPECT_EQ(bad.error().message, "n: 3 must be even");
  EXPECT_THROW(bad.value(), std::runtime_error);
  // Default-constructed is success (what `return {};` yields).
  EXPECT_TRUE(Result<void>{}.ok());
  // Its error passes on unchanged into a Result of another type.
  const Result<Box> b = even_box(3);
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.error().message, "n: 3 must be even");
  EXPECT_EQ(even_box(8)->n, 8);
}

TEST(Result, ErrorKeepsTheVkResult) {
  // An error without a Vulkan call behind it keeps 0 (VK_SUCCESS); a Vulkan error carries its
  // call's result (vk::vulkan_error fills it; vulkan_lifecycle_test checks that path).
  const Error plain{ErrorCode::io_open, "x.json: cannot open"};
  EXPECT_EQ(plain.vk_result, 0);
  const Error vk{ErrorCode::vulkan, "vkAllocateMemory failed: VK_ERROR_OUT_OF_DEVICE_MEMORY", -2};
  const Result<void> r = vk;
  EXPECT_EQ(r.error().vk_result, -2);  // VK_ERROR_OUT_OF_DEVICE_MEMORY
}

}  // namespace
}  // namespace media
