#include "scene/mesh_tools.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <unordered_map>

namespace skin {
namespace {

std::int64_t floorDiv(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && a < 0) ? q - 1 : q;
}

// Exact-position key: welding is for vertices a UV seam duplicated, which exporters write
// with bit-identical positions.
struct PositionKey {
  std::uint32_t x, y, z;
  bool operator==(const PositionKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct PositionKeyHash {
  std::size_t operator()(const PositionKey& k) const {
    std::size_t h = k.x;
    h = h * 0x9E3779B97F4A7C15ull + k.y;
    h = h * 0x9E3779B97F4A7C15ull + k.z;
    return h ^ (h >> 29);
  }
};
PositionKey keyOf(glm::vec3 p) {
  p += glm::vec3(0.0f);  // folds -0 into +0
  PositionKey k{};
  std::memcpy(&k.x, &p.x, 4);
  std::memcpy(&k.y, &p.y, 4);
  std::memcpy(&k.z, &p.z, 4);
  return k;
}

float cornerAngle(const glm::vec3& a, const glm::vec3& b) {
  const float la = glm::length(a);
  const float lb = glm::length(b);
  if (la <= 0.0f || lb <= 0.0f) return 0.0f;
  return std::acos(std::clamp(glm::dot(a, b) / (la * lb), -1.0f, 1.0f));
}

glm::vec3 anyPerpendicular(const glm::vec3& n) {
  const glm::vec3 axis = std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  return glm::normalize(glm::cross(axis, n));
}

template <typename V>
std::optional<std::size_t> firstNonFiniteT(const std::vector<V>& values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    for (int c = 0; c < V::length(); ++c) {
      if (!std::isfinite(values[i][c])) return i;
    }
  }
  return std::nullopt;
}

}  // namespace

void computeSmoothNormals(Mesh& mesh) {
  const std::size_t n = mesh.positions.size();
  std::vector<std::uint32_t> group(n);
  {
    std::unordered_map<PositionKey, std::uint32_t, PositionKeyHash> first;
    first.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      group[i] =
          first.emplace(keyOf(mesh.positions[i]), static_cast<std::uint32_t>(i)).first->second;
    }
  }
  std::vector<glm::vec3> sum(n, glm::vec3(0.0f));
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const std::uint32_t idx[3] = {mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]};
    const glm::vec3 p[3] = {mesh.positions[idx[0]], mesh.positions[idx[1]], mesh.positions[idx[2]]};
    const glm::vec3 face = glm::cross(p[1] - p[0], p[2] - p[0]);
    const float len = glm::length(face);
    if (!(len > 0.0f)) continue;
    const glm::vec3 unit = face / len;
    for (int c = 0; c < 3; ++c) {
      const float angle = cornerAngle(p[(c + 1) % 3] - p[c], p[(c + 2) % 3] - p[c]);
      sum[group[idx[c]]] += angle * unit;
    }
  }
  mesh.normals.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::vec3 s = sum[group[i]];
    const float len = glm::length(s);
    mesh.normals[i] = len > 0.0f ? s / len : glm::vec3(0.0f, 0.0f, 1.0f);
  }
}

void computeTangents(Mesh& mesh, const std::vector<glm::vec2>& uv) {
  const std::size_t n = mesh.positions.size();
  std::vector<glm::vec3> tan(n, glm::vec3(0.0f));
  std::vector<glm::vec3> bitan(n, glm::vec3(0.0f));
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const std::uint32_t i0 = mesh.indices[t], i1 = mesh.indices[t + 1], i2 = mesh.indices[t + 2];
    const glm::vec3 e1 = mesh.positions[i1] - mesh.positions[i0];
    const glm::vec3 e2 = mesh.positions[i2] - mesh.positions[i0];
    const glm::vec2 d1 = uv[i1] - uv[i0];
    const glm::vec2 d2 = uv[i2] - uv[i0];
    const float det = d1.x * d2.y - d2.x * d1.y;
    if (!(std::abs(det) > 0.0f)) continue;
    const float r = 1.0f / det;
    // Lengyel: solve [e1 e2] = [T B] [d1 d2]; unnormalised, so bigger triangles weigh more.
    const glm::vec3 dpdu = (e1 * d2.y - e2 * d1.y) * r;
    const glm::vec3 dpdv = (e2 * d1.x - e1 * d2.x) * r;
    if (!std::isfinite(dpdu.x + dpdu.y + dpdu.z + dpdv.x + dpdv.y + dpdv.z)) continue;
    for (std::uint32_t i : {i0, i1, i2}) {
      tan[i] += dpdu;
      bitan[i] += dpdv;
    }
  }
  mesh.tangents.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::vec3 nrm = mesh.normals[i];
    glm::vec3 t = tan[i] - nrm * glm::dot(nrm, tan[i]);  // Gram-Schmidt
    const float len = glm::length(t);
    t = len > 1e-20f ? t / len : anyPerpendicular(nrm);
    const float w = glm::dot(glm::cross(nrm, t), bitan[i]) < 0.0f ? -1.0f : 1.0f;
    mesh.tangents[i] = glm::vec4(t, w);
  }
}

std::size_t removeDegenerateTriangles(Mesh& mesh, float relative_eps) {
  const Bounds b = localBounds(mesh);
  const glm::vec3 diag = b.max - b.min;
  const float limit = relative_eps * glm::dot(diag, diag);
  std::size_t kept = 0;
  const std::size_t tris = mesh.indices.size() / 3;
  for (std::size_t t = 0; t < tris; ++t) {
    const std::uint32_t i0 = mesh.indices[3 * t], i1 = mesh.indices[3 * t + 1],
                        i2 = mesh.indices[3 * t + 2];
    if (i0 == i1 || i1 == i2 || i0 == i2) continue;
    const glm::vec3 c = glm::cross(mesh.positions[i1] - mesh.positions[i0],
                                   mesh.positions[i2] - mesh.positions[i0]);
    if (!(glm::length(c) > limit)) continue;
    mesh.indices[3 * kept] = i0;
    mesh.indices[3 * kept + 1] = i1;
    mesh.indices[3 * kept + 2] = i2;
    ++kept;
  }
  mesh.indices.resize(3 * kept);
  return tris - kept;
}

std::optional<std::size_t> firstNonFinite(const std::vector<glm::vec2>& v) {
  return firstNonFiniteT(v);
}
std::optional<std::size_t> firstNonFinite(const std::vector<glm::vec3>& v) {
  return firstNonFiniteT(v);
}
std::optional<std::size_t> firstNonFinite(const std::vector<glm::vec4>& v) {
  return firstNonFiniteT(v);
}

std::optional<std::size_t> firstIndexOutOfRange(const Mesh& mesh) {
  for (std::size_t i = 0; i < mesh.indices.size(); ++i) {
    if (mesh.indices[i] >= mesh.positions.size()) return i;
  }
  return std::nullopt;
}

std::optional<std::size_t> firstUvOutsideUnitSquare(const std::vector<glm::vec2>& uv,
                                                    float tolerance) {
  for (std::size_t i = 0; i < uv.size(); ++i) {
    if (!(uv[i].x >= -tolerance && uv[i].x <= 1.0f + tolerance && uv[i].y >= -tolerance &&
          uv[i].y <= 1.0f + tolerance)) {
      return i;
    }
  }
  return std::nullopt;
}

UvRange remapUvsIntoUnitSquare(std::vector<glm::vec2>& uv) {
  if (uv.empty()) return UvRange{};
  UvRange r{glm::vec2(std::numeric_limits<float>::max()),
            glm::vec2(std::numeric_limits<float>::lowest())};
  for (const glm::vec2& t : uv) {
    r.min = glm::min(r.min, t);
    r.max = glm::max(r.max, t);
  }
  // Division in double: a span of a few units must map its ends to exactly 0 and 1.
  const double span = std::max(double{r.max.x} - r.min.x, double{r.max.y} - r.min.y);
  if (!(span > 0.0) || !std::isfinite(span)) return r;
  for (glm::vec2& t : uv) {
    t = glm::vec2(glm::dvec2(glm::dvec2(t) - glm::dvec2(r.min)) / span);
  }
  return r;
}

std::optional<UvOverlap> measureUvOverlap(const std::vector<glm::vec2>& uv,
                                          const std::vector<std::uint32_t>& indices, int grid,
                                          std::size_t max_tests) {
  struct P {
    std::int64_t x, y;
  };
  // Fixed point, 8 sub-texel bits: texel centres and vertices on one integer lattice, so
  // the edge functions below are exact (|value| < (3 * grid * 256)², far inside int64).
  constexpr std::int64_t kSub = 256;
  const double scale = static_cast<double>(grid) * kSub;
  const auto fixed = [&](const glm::vec2& t) {
    const glm::dvec2 c = glm::clamp(glm::dvec2(t), -1.0, 2.0);
    return P{std::llround(c.x * scale), std::llround(c.y * scale)};
  };
  const auto edge = [](const P& a, const P& b, const P& p) {
    return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
  };
  struct Tri {
    P a, b, c;
    int x0, x1, y0, y1;  // texel range of the bounding box, inclusive
  };
  std::vector<Tri> tris;
  tris.reserve(indices.size() / 3);
  std::size_t tests = 0;
  for (std::size_t i = 0; i + 2 < indices.size(); i += 3) {
    if (indices[i] >= uv.size() || indices[i + 1] >= uv.size() || indices[i + 2] >= uv.size()) {
      continue;
    }
    Tri t{fixed(uv[indices[i]]), fixed(uv[indices[i + 1]]), fixed(uv[indices[i + 2]]), 0, 0, 0, 0};
    const std::int64_t area = edge(t.a, t.b, t.c);
    if (area == 0) continue;
    if (area < 0) std::swap(t.b, t.c);  // mirrored charts overlap all the same
    // Texel i's centre is at i * kSub + kSub / 2: the range whose centres can be inside.
    const auto first = [&](std::int64_t v) {
      return static_cast<int>(std::clamp<std::int64_t>(floorDiv(v - kSub / 2, kSub), 0, grid));
    };
    const auto last = [&](std::int64_t v) {
      return static_cast<int>(std::clamp<std::int64_t>(floorDiv(v - kSub / 2, kSub), -1, grid - 1));
    };
    t.x0 = first(std::min({t.a.x, t.b.x, t.c.x}));
    t.y0 = first(std::min({t.a.y, t.b.y, t.c.y}));
    t.x1 = last(std::max({t.a.x, t.b.x, t.c.x}));
    t.y1 = last(std::max({t.a.y, t.b.y, t.c.y}));
    if (t.x1 < t.x0 || t.y1 < t.y0) continue;
    tests += static_cast<std::size_t>(t.x1 - t.x0 + 1) * static_cast<std::size_t>(t.y1 - t.y0 + 1);
    if (tests > max_tests) return std::nullopt;
    tris.push_back(t);
  }
  std::vector<std::uint8_t> count(static_cast<std::size_t>(grid) * grid, 0);
  for (const Tri& t : tris) {
    for (int y = t.y0; y <= t.y1; ++y) {
      for (int x = t.x0; x <= t.x1; ++x) {
        const P p{x * kSub + kSub / 2, y * kSub + kSub / 2};
        if (edge(t.a, t.b, p) > 0 && edge(t.b, t.c, p) > 0 && edge(t.c, t.a, p) > 0) {
          std::uint8_t& n = count[static_cast<std::size_t>(y) * grid + x];
          if (n < 2) ++n;
        }
      }
    }
  }
  UvOverlap out;
  for (std::uint8_t n : count) {
    out.covered_texels += n >= 1;
    out.overlapping_texels += n >= 2;
  }
  return out;
}

Camera frameBounds(const Bounds& bounds, float vertical_fov_deg, float aspect) {
  Camera cam;
  const float fov = glm::radians(std::clamp(vertical_fov_deg, 1.0f, 170.0f));
  const float hfov = 2.0f * std::atan(std::tan(0.5f * fov) * (aspect > 0.0f ? aspect : 1.0f));
  const float radius = std::max(bounds.radius(), 1e-4f);
  // The sphere touches the narrower of the two view cones.
  const float distance = radius / std::sin(0.5f * std::min(fov, hfov));
  cam.target = bounds.center();
  cam.position = cam.target + glm::vec3(0.0f, 0.0f, distance);
  cam.up = glm::vec3(0.0f, 1.0f, 0.0f);
  cam.vertical_fov_deg = glm::degrees(fov);
  // distance > radius always (sin < 1): near halfway to the sphere keeps depth precision.
  cam.near_m = 0.5f * (distance - radius);
  cam.far_m = distance + 2.0f * radius;
  return cam;
}

bool normalizeNormals(std::vector<glm::vec3>& normals) {
  bool all_ok = true;
  for (glm::vec3& n : normals) {
    const float len = glm::length(n);
    if (len > 1e-8f && std::isfinite(len)) {
      n /= len;
    } else {
      all_ok = false;
    }
  }
  return all_ok;
}

Bounds localBounds(const Mesh& mesh) {
  if (mesh.positions.empty()) return Bounds{};
  Bounds b{glm::vec3(std::numeric_limits<float>::max()),
           glm::vec3(std::numeric_limits<float>::lowest())};
  for (const glm::vec3& p : mesh.positions) {
    b.min = glm::min(b.min, p);
    b.max = glm::max(b.max, p);
  }
  return b;
}

Bounds worldBounds(const Scene& scene) {
  Bounds b{glm::vec3(std::numeric_limits<float>::max()),
           glm::vec3(std::numeric_limits<float>::lowest())};
  bool any = false;
  for (const SceneObject& o : scene.objects) {
    for (const glm::vec3& p : o.mesh->positions) {
      const glm::vec3 w = glm::vec3(o.model * glm::vec4(p, 1.0f));
      b.min = glm::min(b.min, w);
      b.max = glm::max(b.max, w);
      any = true;
    }
  }
  return any ? b : Bounds{};
}

}  // namespace skin
