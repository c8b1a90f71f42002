// Guards on what the bench's accuracy measures say about the shipped generic-mesa presets, on
// the default head at CI size: more expensive presets get the scattering closer to the physics
// (red, where skin scatters most), the texture-space blur does what the profile says, and the
// shadow edge on builtin:slab is as wide as the closed form. Every number is computed here;
// the bounds are the goals.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "bench/bench_scatter.hpp"
#include "config/board_catalog.hpp"
#include "gl_test_env.hpp"
#include "reference/edge_response.hpp"
#include "render/renderer.hpp"
#include "scene/default_head.hpp"
#include "setup/settings_resolver.hpp"

namespace skin {
namespace {

constexpr int kWidth = 200;
constexpr int kHeight = 120;

class BenchAccuracy : public test::GlTest {};

TEST_F(BenchAccuracy, PresetsOrderByRedScatteringAndTheBlurAndEdgeMeetTheirGoals) {
  const Scene head = makeDefaultHeadScene();
  const BoardConfig board = resolveBoardConfig("generic-mesa");
  ReferenceOptions options;
  options.width = kWidth;
  options.height = kHeight;
  options.sample_spacing_mm = 1.0;  // CI size: the bench's --quick spacing
  options.use_cache = false;        // computed here, never an older file
  AccuracyProbe probe(caps(), head, options);

  std::map<std::string, BenchRow> rows;
  SettingsOverrides size;
  size.size = ImageSize{kWidth, kHeight};
  for (const std::string name : {"low", "medium", "high"}) {
    BenchRow row;
    row.config.settings = resolveRenderSettings(board, name, size);
    Renderer renderer(caps(), head, row.config.settings);
    renderer.renderFrame();
    probe.measureHead(renderer, row.config.settings, &row);
    probe.measureSlab(row.config.settings, &row);
    rows[name] = row;
  }
  {
    BenchRow row;
    row.config.settings = resolveRenderSettings(board, "high", size);
    row.config.settings.technique = Technique::kPlain;
    Renderer renderer(caps(), head, row.config.settings);
    renderer.renderFrame();
    probe.measureHead(renderer, row.config.settings, &row);
    rows["plain"] = row;
  }
  const auto red = [&](const std::string& name) { return rows[name].scatter_error[0]; };
  for (const auto& [name, row] : rows) {
    ASSERT_TRUE(std::isfinite(row.scatter_error[0])) << name;
    EXPECT_GT(row.scatter_denominator[0], 0.0) << name;
  }
  EXPECT_LT(red("high"), red("medium"));
  EXPECT_LT(red("medium"), red("low"));
  EXPECT_LT(red("low"), red("plain"));
  // Plain adds no scattering: by construction no better than none.
  EXPECT_NEAR(red("plain"), 1.0, 1e-9);

  const BenchRow& high = rows["high"];
  EXPECT_LE(high.blur_error[0], 0.03) << "high's texture-space blur against the profile, red";
  // At the light map's resolution the edge is as wide as E's in red and green, within 10%.
  const glm::dvec3 model = edgeWidth1090Mm();
  for (int c = 0; c < 2; ++c) {
    EXPECT_NEAR(high.edge_width_texture_mm[c] / model[c], 1.0, 0.10)
        << "channel " << c << ": " << high.edge_width_texture_mm[c] << " mm against E's "
        << model[c] << " mm";
  }
}

}  // namespace
}  // namespace skin
