#include "scene/gltf/memory_budget.hpp"

#include <cstdio>
#include <limits>
#include <optional>
#include <utility>

#include "base/checked_arithmetic.hpp"
#include "scene/gltf/prescan.hpp"

namespace skin::gltf {

namespace {

constexpr std::uint64_t kSaturated = std::numeric_limits<std::uint64_t>::max();

std::uint64_t sat(std::optional<std::uint64_t> v) {
  return v ? *v : kSaturated;
}
std::uint64_t mul(std::uint64_t a, std::uint64_t b) {
  return sat(checkedMul<std::uint64_t>(a, b));
}
std::uint64_t add(std::uint64_t a, std::uint64_t b) {
  return sat(checkedAdd<std::uint64_t>(a, b));
}

// A JSON number that is a valid index or count, else nullopt (later stages name the error).
std::optional<std::uint64_t> size(const json* j) {
  if (!j || !j->is_number()) return std::nullopt;
  return checkedSizeFromDouble<std::uint64_t>(j->get<double>());
}

const json* array(const json& doc, const char* key) {
  const auto it = doc.find(key);
  return it != doc.end() && it->is_array() ? &*it : nullptr;
}

std::size_t arraySize(const json& doc, const char* key) {
  const json* a = array(doc, key);
  return a ? a->size() : 0;
}

const json* entry(const json* a, std::uint64_t index) {
  if (!a || index >= a->size()) return nullptr;
  const json& e = (*a)[static_cast<std::size_t>(index)];
  return e.is_object() ? &e : nullptr;
}

std::uint64_t componentsOf(const json* accessor) {
  const json* type = member(accessor, "type");
  if (!type || !type->is_string()) return 16;  // unknown: the largest (MAT4)
  const std::string& t = type->get_ref<const std::string&>();
  if (t == "SCALAR") return 1;
  if (t == "VEC2") return 2;
  if (t == "VEC3") return 3;
  if (t == "VEC4" || t == "MAT2") return 4;
  if (t == "MAT3") return 9;
  return 16;
}

bool isTriangles(const json& primitive) {
  const json* mode = member(&primitive, "mode");
  return !mode || (mode->is_number() && mode->get<double>() == 4.0);
}

// The node tree of the scene the builder will walk, without recursion: instances per mesh.
std::vector<std::uint64_t> countInstances(const LoadContext& ctx, const json& doc) {
  const json* nodes = array(doc, "nodes");
  const std::size_t node_count = nodes ? nodes->size() : 0;
  if (node_count > ctx.options.max_nodes) {
    ctx.fail("the file has " + std::to_string(node_count) + " nodes, over the limit of " +
             std::to_string(ctx.options.max_nodes));
  }
  std::vector<std::int64_t> parent(node_count, -1);
  for (std::size_t i = 0; i < node_count; ++i) {
    const json* children = member(&(*nodes)[i], "children");
    if (!children || !children->is_array()) continue;
    for (const json& c : *children) {
      const std::optional<std::uint64_t> child = size(&c);
      if (!child || *child >= node_count) continue;  // the scene builder names it
      if (parent[*child] >= 0) {
        ctx.fail("node " + std::to_string(*child) + " is a child of node " +
                 std::to_string(parent[*child]) + " and of node " + std::to_string(i) +
                 ": the node hierarchy must be a tree (a cycle?)");
      }
      parent[*child] = static_cast<std::int64_t>(i);
    }
  }
  std::vector<std::uint64_t> instances(arraySize(doc, "meshes"), 0);
  std::vector<std::uint64_t> roots;
  const json* scenes = array(doc, "scenes");
  std::optional<std::uint64_t> scene = size(member(&doc, "scene"));
  if (!scene && scenes && !scenes->empty()) scene = 0;
  if (scene) {
    const json* scene_roots = member(entry(scenes, *scene), "nodes");
    if (scene_roots && scene_roots->is_array()) {
      for (const json& r : *scene_roots) {
        const std::optional<std::uint64_t> root = size(&r);
        if (!root || *root >= node_count) continue;
        if (parent[*root] >= 0) {
          ctx.fail("node " + std::to_string(*root) + " is a root of scene " +
                   std::to_string(*scene) + " and a child of node " +
                   std::to_string(parent[*root]) + " (a cycle?)");
        }
        roots.push_back(*root);
      }
    }
  } else if (node_count > 0) {
    for (std::size_t i = 0; i < node_count; ++i) {
      if (parent[i] < 0) roots.push_back(i);
    }
  } else {
    for (std::uint64_t& n : instances) n = 1;  // no nodes: every mesh once
    return instances;
  }
  std::vector<bool> visited(node_count, false);
  std::vector<std::pair<std::uint64_t, int>> stack;  // node, depth
  for (std::uint64_t r : roots) stack.emplace_back(r, 0);
  while (!stack.empty()) {
    const auto [node, depth] = stack.back();
    stack.pop_back();
    if (visited[node]) {
      ctx.fail("node " + std::to_string(node) + " is reached twice from scene roots (listed " +
               "twice, or a cycle?)");
    }
    visited[node] = true;
    if (depth > kMaxNodeDepth) {
      ctx.fail("node " + std::to_string(node) + ": hierarchy deeper than " +
               std::to_string(kMaxNodeDepth) + " levels");
    }
    const json& n = (*nodes)[node];
    if (const std::optional<std::uint64_t> mesh = size(member(&n, "mesh"));
        mesh && *mesh < instances.size()) {
      ++instances[*mesh];
    }
    const json* children = member(&n, "children");
    if (!children || !children->is_array()) continue;
    for (const json& c : *children) {
      const std::optional<std::uint64_t> child = size(&c);
      if (child && *child < node_count) stack.emplace_back(*child, depth + 1);
    }
  }
  return instances;
}

// The texture indices a material reads (the slots convertMaterial reads).
std::vector<std::uint64_t> materialTextures(const json& material) {
  std::vector<std::uint64_t> out;
  const auto slot = [&](const json* info) {
    if (const std::optional<std::uint64_t> t = size(member(info, "index"))) out.push_back(*t);
  };
  const json* pbr = member(&material, "pbrMetallicRoughness");
  slot(member(pbr, "baseColorTexture"));
  slot(member(pbr, "metallicRoughnessTexture"));
  slot(member(&material, "normalTexture"));
  slot(member(&material, "occlusionTexture"));
  slot(member(member(member(&material, "extensions"), "KHR_materials_diffuse_transmission"),
              "diffuseTransmissionTexture"));
  const json* extras = member(&material, "extras");
  for (const char* key : {"skin_kernel_size_texture", "skin_specular_texture"}) {
    if (const std::optional<std::uint64_t> t = size(member(extras, key))) out.push_back(*t);
  }
  return out;
}

}  // namespace

MemoryLedger::MemoryLedger(std::string file, std::size_t budget_bytes)
    : file_(std::move(file)), budget_bytes_(budget_bytes) {}

void MemoryLedger::add(const std::string& what, std::uint64_t bytes) {
  total_bytes_ = gltf::add(total_bytes_, bytes);
  if (bytes > largest_bytes_ || largest_what_.empty()) {
    largest_bytes_ = bytes;
    largest_what_ = what;
  }
}

void MemoryLedger::check() const {
  if (total_bytes_ <= budget_bytes_) return;
  throw InputError(
      file_ + ": needs " +
      (total_bytes_ == kSaturated ? std::string("more than 2^64 bytes") : megabytes(total_bytes_)) +
      ", over the memory budget of " + megabytes(budget_bytes_) +
      " (--memory-budget MB); the largest item: " + largest_what_ + ", " +
      (largest_bytes_ == kSaturated ? std::string("more than 2^64 bytes")
                                    : megabytes(largest_bytes_)));
}

std::string megabytes(std::uint64_t bytes) {
  char text[48];
  std::snprintf(text, sizeof text, "%.1f MB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return text;
}

JsonTextShape jsonTextShape(const char* text, std::size_t size) {
  JsonTextShape shape;
  bool in_string = false;
  for (std::size_t i = 0; i < size; ++i) {
    const char c = text[i];
    if (in_string) {
      ++shape.string_bytes;
      if (c == '\\') {
        ++i;
        ++shape.string_bytes;
      } else if (c == '"') {
        in_string = false;
      }
    } else {
      ++shape.other_bytes;
      if (c == '"') in_string = true;
    }
  }
  return shape;
}

std::uint64_t parsedJsonBytes(const JsonTextShape& shape) {
  // Strings: their text in our tree, tinygltf's tree and tinygltf's model (a buffer's data: URI
  // stays in Buffer::uri). Everything else: a 16-byte json value per element at worst every
  // 2 bytes ("[0,0,..."), an std::map per "{}" every 3 bytes, with vector growth: up to
  // ~32 bytes per byte, in each of the two trees.
  return add(mul(shape.string_bytes, 3), mul(shape.other_bytes, 64));
}

SceneDemand chargeScene(const LoadContext& ctx, const json& doc, MemoryLedger& ledger) {
  // tinygltf's model: one object per array entry.
  const auto objects = [&](const char* key, std::uint64_t bytes_each) {
    const std::size_t n = arraySize(doc, key);
    if (n > 0) {
      ledger.add(std::to_string(n) + " " + key + " as tinygltf objects", mul(n, bytes_each));
    }
  };
  objects("nodes", sizeof(tinygltf::Node));
  objects("meshes", sizeof(tinygltf::Mesh));
  objects("accessors", sizeof(tinygltf::Accessor));
  objects("bufferViews", sizeof(tinygltf::BufferView));
  objects("buffers", sizeof(tinygltf::Buffer));
  objects("images", sizeof(tinygltf::Image));
  objects("textures", sizeof(tinygltf::Texture));
  objects("samplers", sizeof(tinygltf::Sampler));
  objects("materials", sizeof(tinygltf::Material));
  objects("cameras", sizeof(tinygltf::Camera));
  objects("skins", sizeof(tinygltf::Skin));
  objects("animations", sizeof(tinygltf::Animation));
  objects("scenes", sizeof(tinygltf::Scene));
  const json* meshes = array(doc, "meshes");
  std::uint64_t primitives = 0;
  if (meshes) {
    for (const json& m : *meshes) {
      const json* p = member(&m, "primitives");
      if (p && p->is_array()) primitives = add(primitives, p->size());
    }
  }
  if (primitives > 0) {
    ledger.add(std::to_string(primitives) + " primitives as tinygltf objects",
               mul(primitives, sizeof(tinygltf::Primitive)));
  }
  if (const json* buffers = array(doc, "buffers")) {
    for (std::size_t i = 0; i < buffers->size(); ++i) {
      if (const std::optional<std::uint64_t> len = size(member(&(*buffers)[i], "byteLength"))) {
        ledger.add("buffer " + std::to_string(i) + " (byteLength " + std::to_string(*len) + ")",
                   *len);
      }
    }
  }

  const std::vector<std::uint64_t> instances = countInstances(ctx, doc);
  const json* accessors = array(doc, "accessors");
  const json* materials = array(doc, "materials");
  std::vector<std::uint64_t> material_objects(materials ? materials->size() : 0, 0);
  std::vector<std::uint64_t> material_primitives(material_objects.size(), 0);
  std::uint64_t scene_objects = 0;
  for (std::size_t m = 0; m < instances.size(); ++m) {
    if (instances[m] == 0) continue;
    const json* prims = member(entry(meshes, m), "primitives");
    if (!prims || !prims->is_array()) continue;
    for (std::size_t p = 0; p < prims->size(); ++p) {
      const json& prim = (*prims)[p];
      if (!prim.is_object() || !isTriangles(prim)) continue;
      scene_objects = add(scene_objects, instances[m]);
      const json* material = nullptr;
      if (const std::optional<std::uint64_t> mat = size(member(&prim, "material"));
          mat && *mat < material_objects.size()) {
        material_objects[*mat] = add(material_objects[*mat], instances[m]);
        material_primitives[*mat] = add(material_primitives[*mat], 1);
        material = entry(materials, *mat);
      }
      // Mesh as scene.hpp stores it: positions and normals (computed when absent) 12 bytes a
      // vertex, tangents 16 (when present or a normal map needs them), UV sets 8, indices 4.
      std::uint64_t vertices = 0, largest_accessor = 0;
      std::uint64_t vertex_bytes = 24;
      const json* attributes = member(&prim, "attributes");
      const auto accessorCount = [&](const json* index, std::uint64_t* values) {
        const std::optional<std::uint64_t> a = size(index);
        const json* acc = a ? entry(accessors, *a) : nullptr;
        const std::uint64_t count = size(member(acc, "count")).value_or(0);
        *values = mul(count, componentsOf(acc));
        return count;
      };
      if (attributes && attributes->is_object()) {
        for (auto it = attributes->begin(); it != attributes->end(); ++it) {
          std::uint64_t values = 0;
          const std::uint64_t count = accessorCount(&it.value(), &values);
          if (count > vertices) vertices = count;
          if (mul(values, 4) > largest_accessor) largest_accessor = mul(values, 4);
          if (it.key() == "TEXCOORD_0" || it.key() == "TEXCOORD_1") vertex_bytes += 8;
        }
      }
      if ((attributes && attributes->contains("TANGENT")) ||
          member(material, "normalTexture") != nullptr) {
        vertex_bytes += 16;
      }
      std::uint64_t index_values = 0;
      const std::uint64_t indices = prim.contains("indices")
                                        ? accessorCount(member(&prim, "indices"), &index_values)
                                        : vertices;
      if (mul(indices, 4) > largest_accessor) largest_accessor = mul(indices, 4);
      const std::uint64_t mesh_bytes = add(mul(vertices, vertex_bytes), mul(indices, 4));
      // Decoded once and shared by every instance's object (SharedMesh); while decoding the
      // largest accessor's values are held twice (as read, then as vectors).
      ledger.add("mesh " + std::to_string(m) + " primitive " + std::to_string(p) + " (" +
                     std::to_string(vertices) + " vertices, " + std::to_string(indices) +
                     " indices) decoded once for " + std::to_string(instances[m]) + " objects",
                 add(mesh_bytes, largest_accessor));
    }
  }
  if (scene_objects > ctx.options.max_scene_objects) {
    ctx.fail("the scene has " + std::to_string(scene_objects) +
             " objects (mesh instances × triangle primitives), over the limit of " +
             std::to_string(ctx.options.max_scene_objects));
  }
  // Each object itself: sizeof(SceneObject) (transform, role, Material fields, the shared
  // mesh handle), with room for its strings on the heap.
  static_assert(sizeof(SceneObject) <= 1024, "the per-object bound below");
  ledger.add(std::to_string(scene_objects) + " scene objects", mul(scene_objects, 1024));

  SceneDemand demand;
  demand.image_copies.assign(arraySize(doc, "images"), 0);
  const json* textures = array(doc, "textures");
  for (std::size_t m = 0; m < material_objects.size(); ++m) {
    if (material_objects[m] == 0) continue;
    for (std::uint64_t t : materialTextures((*materials)[m])) {
      const std::optional<std::uint64_t> source = size(member(entry(textures, t), "source"));
      if (!source || *source >= demand.image_copies.size()) continue;
      // One copy in the converted material, one in each primitive's finished object (the
      // template its instances copy) and one in each object holding it.
      std::uint64_t copies = add(demand.image_copies[*source],
                                 add(add(material_objects[m], material_primitives[m]), 1));
      if (copies >= std::numeric_limits<std::uint32_t>::max())
        copies = std::numeric_limits<std::uint32_t>::max() - 1;
      demand.image_copies[*source] = static_cast<std::uint32_t>(copies);
    }
  }
  for (std::uint32_t& c : demand.image_copies) {
    if (c > 0) ++c;  // tinygltf's decoded copy
  }
  ledger.check();
  return demand;
}

}  // namespace skin::gltf
