#include "app/stage_files.hpp"

#include "base/image_io.hpp"

namespace skin {

void StageFiles::stage(const std::string& name, int width, int height,
                       const std::vector<std::uint8_t>& rgba8) {
  writePng(dir_ + "/" + name, width, height, 4, rgba8);
}

}  // namespace skin
