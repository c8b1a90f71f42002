// The bounds checks of accessor reads as pure functions of the sizes, templated on the size
// type so that tests run them with std::uint32_t (what size_t is on armhf) and see that a
// 32-bit wrap of offset + stride × (count - 1) + element is refused, not read.
#pragma once

#include <optional>

#include "base/checked_arithmetic.hpp"

namespace skin::gltf {

// True when [view_offset, view_offset + view_length) lies in a buffer of `buffer_size` bytes.
template <typename Size>
constexpr bool viewFitsInBuffer(Size buffer_size, Size view_offset, Size view_length) {
  const std::optional<Size> end = checkedAdd<Size>(view_offset, view_length);
  return end && *end <= buffer_size;
}

// The bytes `count` elements of `element_bytes`, `stride` apart, starting at `offset`, reach
// to: offset + stride × (count - 1) + element_bytes; nullopt when that does not fit in Size.
template <typename Size>
constexpr std::optional<Size> elementsEnd(Size offset, Size stride, Size count,
                                          Size element_bytes) {
  if (count == 0) return offset;
  return checkedAdd<Size>(checkedAdd<Size>(checkedMul<Size>(stride, count - 1), element_bytes),
                          offset);
}

// True when those elements lie in a view of `view_length` bytes.
template <typename Size>
constexpr bool elementsFitInView(Size view_length, Size offset, Size stride, Size count,
                                 Size element_bytes) {
  const std::optional<Size> end = elementsEnd<Size>(offset, stride, count, element_bytes);
  return end && *end <= view_length;
}

}  // namespace skin::gltf
