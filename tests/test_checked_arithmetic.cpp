// base/checked_arithmetic.hpp with a 32-bit size type, so that a wrap armhf would meet is
// caught on 64-bit CI too: each wrap is an operation whose true result needs 33 bits.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "base/checked_arithmetic.hpp"

namespace skin {
namespace {

using U32 = std::uint32_t;
constexpr U32 kMax32 = std::numeric_limits<U32>::max();

TEST(CheckedArithmetic, AddsUpToTheLimitAndRefusesOnePast) {
  EXPECT_EQ(checkedAdd<U32>(kMax32 - 1, 1), kMax32);
  EXPECT_FALSE(checkedAdd<U32>(kMax32, 1));
  EXPECT_FALSE(checkedAdd<U32>(0x80000000u, 0x80000000u));  // 2^32 exactly: wraps to 0
  EXPECT_EQ(checkedAdd<U32>(0, 0), 0u);
}

TEST(CheckedArithmetic, MultipliesUpToTheLimitAndRefusesOnePast) {
  EXPECT_EQ(checkedMul<U32>(65535u, 65537u), kMax32);  // 2^32 - 1 = 3·5·17·257·65537
  EXPECT_FALSE(checkedMul<U32>(65536u, 65536u));       // 2^32: wraps to 0
  EXPECT_FALSE(checkedMul<U32>(3u, 0x55555556u));      // 2^32 + 2: wraps to 2
  EXPECT_EQ(checkedMul<U32>(0u, kMax32), 0u);
  EXPECT_EQ(checkedMul<U32>(kMax32, 1u), kMax32);
}

// offset + stride × (count - 1) + element, the accessor formula, with the numbers of a file
// that declares 2^30 four-byte elements at offset 8: 4 GiB + 4, which a 32-bit size_t wraps to 4.
TEST(CheckedArithmetic, ChainsPropagateAWrapAnywhereInTheFormula) {
  const U32 offset = 8, stride = 4, count = 1u << 30, element = 4;
  EXPECT_EQ(static_cast<U32>(offset + stride * (count - 1) + element), 8u);  // the wrap itself
  EXPECT_FALSE(
      checkedAdd<U32>(checkedAdd<U32>(checkedMul<U32>(stride, count - 1), element), offset));
  const U32 ok_count = (1u << 30) - 3;
  EXPECT_EQ(
      checkedAdd<U32>(checkedAdd<U32>(checkedMul<U32>(stride, ok_count - 1), element), offset),
      U32{4} * ok_count + 8);
  // image width × height × channels: 65536 × 65536 × 4 claimed by a 30-byte header
  EXPECT_FALSE(checkedMul<U32>(checkedMul<U32>(65536u, 65536u), 4u));
  EXPECT_EQ(checkedMul<std::uint64_t>(checkedMul<std::uint64_t>(65536u, 65536u), 4u),
            std::uint64_t{1} << 34);
}

TEST(CheckedArithmetic, JsonNumbersBecomeSizesOnlyWhenTheyAreOne) {
  EXPECT_EQ(checkedSizeFromDouble<U32>(4294967295.0), kMax32);
  EXPECT_FALSE(checkedSizeFromDouble<U32>(4294967296.0));
  EXPECT_FALSE(checkedSizeFromDouble<U32>(-1.0));
  EXPECT_FALSE(checkedSizeFromDouble<U32>(1.5));
  EXPECT_FALSE(checkedSizeFromDouble<U32>(std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(checkedSizeFromDouble<U32>(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(checkedSizeFromDouble<std::uint64_t>(18446744073709551616.0));  // 2^64
  EXPECT_EQ(checkedSizeFromDouble<std::uint64_t>(9007199254740992.0), std::uint64_t{1} << 53);
}

}  // namespace
}  // namespace skin
