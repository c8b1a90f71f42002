// Sizes and offsets computed from a file's numbers (offset + count × stride, byteLength sums,
// width × height × channels, memory-budget sums), checked for wrap-around. Templated on the
// size type so that the same code is tested with std::uint32_t: on 64-bit CI a 32-bit size_t
// (armhf Raspberry Pi OS) would otherwise never wrap. nullopt means "does not fit in T".
#pragma once

#include <cmath>
#include <limits>
#include <optional>
#include <type_traits>

namespace skin {

template <typename T>
constexpr std::optional<T> checkedAdd(T a, T b) {
  static_assert(std::is_unsigned_v<T>, "sizes are unsigned");
  if (a > std::numeric_limits<T>::max() - b) return std::nullopt;
  return static_cast<T>(a + b);
}

template <typename T>
constexpr std::optional<T> checkedMul(T a, T b) {
  static_assert(std::is_unsigned_v<T>, "sizes are unsigned");
  if (a != 0 && b > std::numeric_limits<T>::max() / a) return std::nullopt;
  return static_cast<T>(a * b);
}

// The same on results that may already have overflowed, so chains read as the formula:
// checkedAdd(checkedMul(stride, count - 1), elem).
template <typename T>
constexpr std::optional<T> checkedAdd(std::optional<T> a, std::optional<T> b) {
  if (!a || !b) return std::nullopt;
  return checkedAdd<T>(*a, *b);
}
template <typename T>
constexpr std::optional<T> checkedAdd(std::optional<T> a, T b) {
  return checkedAdd<T>(a, std::optional<T>(b));
}
template <typename T>
constexpr std::optional<T> checkedMul(std::optional<T> a, std::optional<T> b) {
  if (!a || !b) return std::nullopt;
  return checkedMul<T>(*a, *b);
}
template <typename T>
constexpr std::optional<T> checkedMul(std::optional<T> a, T b) {
  return checkedMul<T>(a, std::optional<T>(b));
}

// A JSON number as a size: nullopt unless it is finite, a whole number, >= 0 and fits in T
// (JSON numbers arrive as double; casting an out-of-range double is undefined behaviour).
template <typename T>
std::optional<T> checkedSizeFromDouble(double value) {
  static_assert(std::is_unsigned_v<T>, "sizes are unsigned");
  if (!std::isfinite(value) || value < 0.0 || value != std::floor(value)) return std::nullopt;
  // max() + 1 is a power of two, exactly representable; max() itself may not be.
  constexpr double kLimit = static_cast<double>(std::numeric_limits<T>::max() / 2 + 1) * 2.0;
  if (value >= kLimit) return std::nullopt;
  return static_cast<T>(value);
}

}  // namespace skin
