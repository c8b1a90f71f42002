// The error every config reader throws for bad input.
#pragma once

#include <stdexcept>

namespace skin {

// Bad input in a board file or board name. The message is one line: the file, the key path and
// what was allowed. The app maps it to exit code 2.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace skin
