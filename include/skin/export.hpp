// What the library exports. Everything else in it is built with hidden visibility and, in the
// static library, localized after a relocatable link (cmake/skin_library.cmake), so only the
// skin::api names below are global symbols of libskin-es.
#pragma once

#if defined(__GNUC__) || defined(__clang__)
#define SKIN_API __attribute__((visibility("default")))
#else
#define SKIN_API
#endif
