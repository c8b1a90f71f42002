// Bad input found after the command line was parsed: an option value the board or the live
// context rejects, a script or a file that cannot be used. One line naming the option; the
// commands map it to exit code 2.
#pragma once

#include <stdexcept>

namespace skin {

class BadOption : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace skin
