// The one exception type for bad input files: the message is a single line that names the
// file, the object inside it and what is wrong. The app maps it to exit code 2.
#pragma once

#include <stdexcept>
#include <string>

namespace skin {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace skin
