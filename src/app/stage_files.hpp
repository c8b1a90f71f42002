// `render --dump-dir DIR`: every stage the renderer hands over becomes DIR/<name> (PNG, written
// atomically).
#pragma once

#include <string>

#include "render/stage_sink.hpp"

namespace skin {

class StageFiles final : public StageSink {
 public:
  explicit StageFiles(std::string dir) : dir_(std::move(dir)) {}
  void stage(const std::string& name, int width, int height,
             const std::vector<std::uint8_t>& rgba8) override;

 private:
  std::string dir_;
};

}  // namespace skin
