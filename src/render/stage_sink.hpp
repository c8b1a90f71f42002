// Where the renderer hands the stages of a frame for a person to look at (`render --dump-dir`):
// the renderer reads each stage back and gives it away; what becomes of it (PNG files, a test's
// memory) is the sink's business, so the renderer writes no files.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace skin {

class StageSink {
 public:
  virtual ~StageSink() = default;
  // One stage as a displayable RGBA8 image, row 0 at the top. `name` is a file name such as
  // "lightmap_1_blur.png".
  virtual void stage(const std::string& name, int width, int height,
                     const std::vector<std::uint8_t>& rgba8) = 0;
};

}  // namespace skin
