// The built-in head as geometry and textures, on the CPU: closed and outward-wound, charts that
// fill the atlas and stay apart when it is downsampled, thin ears, a tessellation that resolves
// its own curvature, eyes that show only through the lids, and textures with the features the
// texture-space passes act on (kernel-size map) and no regular pattern.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstring>
#include <iostream>
#include <map>
#include <numeric>
#include <tuple>

#include "scene/default_head.hpp"
#include "scene/head/head_atlas.hpp"
#include "scene/head/head_shape.hpp"
#include "scene/mesh_tools.hpp"

namespace skin {
namespace {

const Scene& fullHead() {
  static const Scene scene = makeDefaultHeadScene();
  return scene;
}
const Mesh& skinMesh() {
  return fullHead().objects.at(0).mesh;
}

bool inRect(const glm::vec2& uv, const ChartRect& r, float eps = 1e-5f) {
  return uv.x >= r.origin.x - eps && uv.y >= r.origin.y - eps &&
         uv.x <= r.origin.x + r.size.x + eps && uv.y <= r.origin.y + r.size.y + eps;
}

bool isEarVertex(const Mesh& m, std::uint32_t i) {
  return inRect(m.uv0[i], defaultHeadChart(HeadChart::kRightEar)) ||
         inRect(m.uv0[i], defaultHeadChart(HeadChart::kLeftEar));
}

// UV islands: triangles joined through shared vertex indices.
std::vector<int> uvIslands(const Mesh& m, int* count) {
  std::vector<std::uint32_t> parent(m.vertexCount());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (std::size_t k = 0; k < m.indices.size(); k += 3) {
    parent[find(m.indices[k + 1])] = find(m.indices[k]);
    parent[find(m.indices[k + 2])] = find(m.indices[k]);
  }
  std::map<std::uint32_t, int> label;
  std::vector<int> island(m.triangleCount());
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    const std::uint32_t root = find(m.indices[3 * t]);
    auto it = label.emplace(root, static_cast<int>(label.size())).first;
    island[t] = it->second;
  }
  *count = static_cast<int>(label.size());
  return island;
}

// Island id of each texel centre of a size² raster (-1: none), by edge functions.
std::vector<int> rasterizeIslands(const Mesh& m, const std::vector<int>& island, int size) {
  std::vector<int> ids(static_cast<std::size_t>(size) * size, -1);
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    const glm::vec2 a = m.uv0[m.indices[3 * t]] * float(size);
    const glm::vec2 b = m.uv0[m.indices[3 * t + 1]] * float(size);
    const glm::vec2 c = m.uv0[m.indices[3 * t + 2]] * float(size);
    const float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    if (area == 0.0f) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x, b.x, c.x}))));
    const int x1 = std::min(size - 1, static_cast<int>(std::ceil(std::max({a.x, b.x, c.x}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y, b.y, c.y}))));
    const int y1 = std::min(size - 1, static_cast<int>(std::ceil(std::max({a.y, b.y, c.y}))));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const glm::vec2 p(x + 0.5f, y + 0.5f);
        auto edge = [&](glm::vec2 u, glm::vec2 v) {
          return ((v.x - u.x) * (p.y - u.y) - (v.y - u.y) * (p.x - u.x)) * area;
        };
        if (edge(a, b) >= 0 && edge(b, c) >= 0 && edge(c, a) >= 0) {
          ids[static_cast<std::size_t>(y) * size + x] = island[t];
        }
      }
    }
  }
  return ids;
}

TEST(DefaultHead, IsClosedAndWoundOutward) {
  const Mesh& m = skinMesh();
  // Weld by exact position: shared chart borders are built from bit-identical parameters.
  std::map<std::tuple<float, float, float>, std::uint32_t> welded;
  std::vector<std::uint32_t> id(m.vertexCount());
  for (std::size_t i = 0; i < m.vertexCount(); ++i) {
    const glm::vec3& p = m.positions[i];
    id[i] =
        welded.emplace(std::make_tuple(p.x, p.y, p.z), static_cast<std::uint32_t>(welded.size()))
            .first->second;
  }
  // Every directed edge appears once and its reverse once: closed, consistently oriented.
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (std::size_t k = 0; k < m.indices.size(); k += 3) {
    for (int e = 0; e < 3; ++e) {
      ++directed[{id[m.indices[k + e]], id[m.indices[k + (e + 1) % 3]]}];
    }
  }
  int bad = 0;
  for (const auto& [edge, n] : directed) {
    const auto reverse = directed.find({edge.second, edge.first});
    if (n != 1 || reverse == directed.end() || reverse->second != 1) ++bad;
  }
  EXPECT_EQ(bad, 0) << "of " << directed.size() << " directed edges";
  // Outward: the skull away from the centre (it is star-shaped), the ears along their normals.
  int inward = 0;
  for (std::size_t k = 0; k < m.indices.size(); k += 3) {
    const std::uint32_t i0 = m.indices[k], i1 = m.indices[k + 1], i2 = m.indices[k + 2];
    const glm::vec3 n =
        glm::cross(m.positions[i1] - m.positions[i0], m.positions[i2] - m.positions[i0]);
    const glm::vec3 out = isEarVertex(m, i0) ? m.normals[i0] + m.normals[i1] + m.normals[i2]
                                             : m.positions[i0] + m.positions[i1] + m.positions[i2];
    if (glm::dot(n, out) <= 0.0f) ++inward;
  }
  EXPECT_EQ(inward, 0);
}

TEST(DefaultHead, ChartsFillTheAtlasFaceFirstAndStayApartAtAQuarter) {
  const Mesh& m = skinMesh();
  int islands = 0;
  const std::vector<int> island = uvIslands(m, &islands);
  // Face, back, crown, neck, and two faces per ear.
  EXPECT_EQ(islands, 8);
  constexpr int kSize = 1024;
  const std::vector<int> ids = rasterizeIslands(m, island, kSize);
  std::vector<std::size_t> texels(static_cast<std::size_t>(islands), 0);
  for (int v : ids) {
    if (v >= 0) ++texels[static_cast<std::size_t>(v)];
  }
  const std::size_t covered = std::accumulate(texels.begin(), texels.end(), std::size_t{0});
  const double fill = double(covered) / (kSize * kSize);
  EXPECT_GE(fill, 0.75) << "charts alone (no dilation ring) cover " << fill;
  // The face chart is the island of the vertex at the nose tip's direction, and the largest.
  const glm::vec2 nose_uv = head::bandUv(HeadChart::kFace, 0.0f, -0.3f);
  const int face = ids[static_cast<std::size_t>(nose_uv.y * kSize) * kSize +
                       static_cast<std::size_t>(nose_uv.x * kSize)];
  ASSERT_GE(face, 0);
  EXPECT_EQ(std::max_element(texels.begin(), texels.end()) - texels.begin(), face);
  EXPECT_GT(double(texels[face]) / (kSize * kSize), 0.5);
  // Downsampled 4x (256²), no block holds two islands and no two neighbouring blocks do: 8
  // texels of gutter at 1024 at least, so mip level 2 and its bilinear footprint keep charts
  // apart.
  constexpr int kBlocks = kSize / 4;
  std::vector<int> block(static_cast<std::size_t>(kBlocks) * kBlocks, -1);
  int mixed = 0;
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      const int v = ids[static_cast<std::size_t>(y) * kSize + x];
      if (v < 0) continue;
      int& b = block[static_cast<std::size_t>(y / 4) * kBlocks + x / 4];
      if (b >= 0 && b != v) ++mixed;
      b = v;
    }
  }
  EXPECT_EQ(mixed, 0);
  int touching = 0;
  for (int y = 0; y + 1 < kBlocks; ++y) {
    for (int x = 0; x + 1 < kBlocks; ++x) {
      const int a = block[static_cast<std::size_t>(y) * kBlocks + x];
      if (a < 0) continue;
      for (auto [dx, dy] : {std::pair{1, 0}, {0, 1}, {1, 1}}) {
        const int b = block[static_cast<std::size_t>(y + dy) * kBlocks + x + dx];
        if (b >= 0 && b != a) ++touching;
      }
      if (x > 0) {
        const int b = block[static_cast<std::size_t>(y + 1) * kBlocks + x - 1];
        if (b >= 0 && b != a) ++touching;
      }
    }
  }
  EXPECT_EQ(touching, 0);
  // Every triangle lies inside the chart rectangle its first vertex is in.
  int outside = 0;
  for (std::size_t k = 0; k < m.indices.size(); k += 3) {
    for (int c = 0; c < kHeadChartCount; ++c) {
      const ChartRect r = defaultHeadChart(static_cast<HeadChart>(c));
      if (!inRect(m.uv0[m.indices[k]], r)) continue;
      if (!inRect(m.uv0[m.indices[k + 1]], r) || !inRect(m.uv0[m.indices[k + 2]], r)) ++outside;
    }
  }
  EXPECT_EQ(outside, 0);
}

TEST(DefaultHead, FacetsStayBelowAPixel) {
  // How far each flat triangle lies from the surface it stands for (at its centroid, along the
  // ray from the centre): the depth of a facet, seen on silhouettes and in shading. The default
  // camera puts 1548 px on a metre at the head (0.65 mm a pixel at 800x480); a 1024² close-up
  // of the face, ~0.15 mm. The lid openings are excluded: their socket wall is hidden behind
  // the eyeball.
  const Mesh& m = skinMesh();
  std::vector<float> depth_mm;
  for (std::size_t k = 0; k < m.indices.size(); k += 3) {
    if (isEarVertex(m, m.indices[k])) continue;
    const glm::vec3 c = (m.positions[m.indices[k]] + m.positions[m.indices[k + 1]] +
                         m.positions[m.indices[k + 2]]) /
                        3.0f;
    const glm::vec3 d = glm::normalize(c);
    const head::FaceCoordinates f = head::faceCoordinates(d);
    if (f.front > 0.0f && head::eyeRingParameter(f) < 1.15f) continue;
    depth_mm.push_back(1e3f * std::abs(head::skinRadius(d) - glm::length(c)));
  }
  std::sort(depth_mm.begin(), depth_mm.end());
  const float p99 = depth_mm[depth_mm.size() * 99 / 100];
  EXPECT_LT(depth_mm.back(), 0.65f) << "deepest facet, mm";
  EXPECT_LT(p99, 0.2f) << "99th percentile, mm";
}

TEST(DefaultHead, EarsAreThinFlapsStandingOffTheHead) {
  const HeadLandmarks l = defaultHeadLandmarks();
  // A few millimetres thick, where the kernel-size map and the scattering show.
  EXPECT_GT(2.0f * l.ear_half_thickness_m, 0.002f);
  EXPECT_LT(2.0f * l.ear_half_thickness_m, 0.006f);
  for (int side : {1, -1}) {
    const float mid =
        glm::length(head::earPoint(side, 0.0f, 0.0f, 1) - head::earPoint(side, 0.0f, 0.0f, -1));
    EXPECT_GT(mid, 0.002f);
    EXPECT_LT(mid, 0.004f);
    // The back edge of the flap (alpha = 0 is the edge away from the root) stands > 8 mm off
    // the skull along the ray from the centre.
    const glm::vec3 back_edge = head::earPoint(side, 1.0f, 0.0f, 1);
    const glm::vec3 d = glm::normalize(back_edge);
    EXPECT_GT(glm::length(back_edge) - head::skinRadius(d), 0.008f) << "side " << side;
  }
}

TEST(DefaultHead, EyesShowThroughTheLidsOnly) {
  for (int side : {1, -1}) {
    const head::Eye eye = head::eyeball(side);
    // Along the ray from the centre through the eyeball's front, the skin lies behind it.
    const glm::vec3 front = eye.centre + glm::vec3(0.0f, 0.0f, eye.radius_m);
    EXPECT_LT(head::skinRadius(glm::normalize(front)), glm::length(front) - 0.002f);
    // 8 mm above and 12 mm beside the eye's centre the skin covers the eyeball: the skin is in
    // front of the sphere along those rays.
    for (glm::vec2 offset :
         {glm::vec2(0.0f, 0.008f), glm::vec2(0.0f, -0.008f), glm::vec2(0.016f, 0.0f)}) {
      const glm::vec3 p = eye.centre + glm::vec3(offset.x * side, offset.y, eye.radius_m * 0.9f);
      const glm::vec3 d = glm::normalize(p);
      // Where the ray from the centre leaves the eyeball, if it meets it.
      const float b = glm::dot(d, eye.centre);
      const float disc = b * b - (glm::dot(eye.centre, eye.centre) - eye.radius_m * eye.radius_m);
      if (disc < 0.0f) continue;
      EXPECT_GT(head::skinRadius(d), b + std::sqrt(disc))
          << "side " << side << " offset " << offset.x << "," << offset.y;
    }
  }
}

TEST(DefaultHead, ProportionsOfAnAdultHead) {
  const Bounds b = localBounds(skinMesh());
  const HeadLandmarks l = defaultHeadLandmarks();
  EXPECT_NEAR(b.max.y - l.chin.y, 0.225, 0.02);  // chin to crown
  EXPECT_NEAR(b.max.x - b.min.x, 0.18, 0.03);    // ear tips included
  EXPECT_GT(l.nose_tip.z, l.mouth_centre.z + 0.012f);
  EXPECT_GT(l.mouth_centre.z, l.chin.z - 0.01f);
  EXPECT_GT(l.nose_tip.z, b.max.z - 1e-3f);  // the nose is the front-most point
}

TEST(DefaultHead, KernelSizeMapIsLargerOnTheEarsAndTheNoseTip) {
  const Image& k = *fullHead().objects[0].material.kernel_size_map;
  auto at = [&](glm::vec2 uv) { return k.at(int(uv.x * k.width), int(uv.y * k.height), 0); };
  const ChartRect ear = defaultHeadChart(HeadChart::kRightEar);
  EXPECT_EQ(at(ear.origin + 0.25f * ear.size), 255);  // 2x on the ears
  const glm::vec3 tip = glm::normalize(defaultHeadLandmarks().nose_tip);
  const float tip_azimuth = std::atan2(tip.x, tip.z), tip_elevation = std::asin(tip.y);
  EXPECT_GT(at(head::bandUv(HeadChart::kFace, tip_azimuth, tip_elevation)), 160);
  EXPECT_EQ(at(head::bandUv(HeadChart::kFace, 0.9f, 0.0f)), 128);  // the side of the face: 1x
}

// The albedo over a 64x64 patch of cheek: its spectrum has no peak (the old head's sine
// pattern put most of the patch's variance into four bins).
TEST(DefaultHead, AlbedoHasNoRegularPattern) {
  const Image& a = *fullHead().objects[0].material.base_color;
  const glm::vec2 cheek = head::bandUv(HeadChart::kFace, 0.45f, -0.25f);
  constexpr int kN = 64;
  const int x0 = int(cheek.x * a.width) - kN / 2, y0 = int(cheek.y * a.height) - kN / 2;
  std::vector<double> g(kN * kN);
  double mean = 0;
  for (int y = 0; y < kN; ++y) {
    for (int x = 0; x < kN; ++x) mean += g[y * kN + x] = a.at(x0 + x, y0 + y, 1);
  }
  mean /= kN * kN;
  double total = 0, peak = 0;
  for (int v = 0; v < kN; ++v) {
    for (int u = 0; u < kN; ++u) {
      if (u == 0 && v == 0) continue;
      std::complex<double> sum = 0;
      for (int y = 0; y < kN; ++y) {
        for (int x = 0; x < kN; ++x) {
          sum += (g[y * kN + x] - mean) * std::polar(1.0, -2.0 * M_PI * (u * x + v * y) / kN);
        }
      }
      const double e = std::norm(sum);
      total += e;
      // Low frequencies are the intended blotches: a pattern is a peak away from them.
      if (std::max(std::min(u, kN - u), std::min(v, kN - v)) > 3) peak = std::max(peak, e);
    }
  }
  ASSERT_GT(total, 0.0) << "the cheek has some variation";
  EXPECT_LT(peak / total, 0.02);
}

TEST(DefaultHead, IsDeterministicAndReportsItsSize) {
  const auto start = std::chrono::steady_clock::now();
  const Scene again = makeDefaultHeadScene();
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const Mesh& m = again.objects[0].mesh;
  ASSERT_EQ(m.positions.size(), skinMesh().positions.size());
  EXPECT_EQ(std::memcmp(m.positions.data(), skinMesh().positions.data(),
                        m.positions.size() * sizeof(glm::vec3)),
            0);
  EXPECT_EQ(again.objects[0].material.base_color->pixels,
            fullHead().objects[0].material.base_color->pixels);
  std::size_t vertices = 0, triangles = 0;
  for (const auto& o : again.objects) {
    vertices += o.mesh->vertexCount();
    triangles += o.mesh->triangleCount();
  }
  // Informational (not a timed test): the closing note quotes it.
  std::cout << "built-in head: " << vertices << " vertices, " << triangles << " triangles (skin "
            << m.vertexCount() << "), built in " << ms << " ms\n";
  EXPECT_EQ(again.objects[1].role, MeshRole::kOpaque);  // the eyes
  EXPECT_EQ(again.objects[2].role, MeshRole::kHair);
  EXPECT_FALSE(again.ambient.isZero());
}

}  // namespace
}  // namespace skin
