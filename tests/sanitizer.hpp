// Whether this test binary runs under AddressSanitizer. Its quarantine keeps freed memory
// resident on purpose (to catch use after free), so resident-memory bounds measure the
// quarantine there, not the program: such tests check them only in normal builds.
#pragma once

namespace skin::test {

constexpr bool underAddressSanitizer() {
#if defined(__SANITIZE_ADDRESS__)
  return true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  return true;
#else
  return false;
#endif
#else
  return false;
#endif
}

}  // namespace skin::test
