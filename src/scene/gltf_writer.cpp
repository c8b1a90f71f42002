#include "scene/gltf_writer.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <tiny_gltf.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "base/image_io.hpp"

namespace skin {
namespace {

using tinygltf::Value;

Value number(double v) {
  return Value(v);
}

Value vec3Value(const glm::vec3& v) {
  return Value(Value::Array{number(v.x), number(v.y), number(v.z)});
}

class GlbBuilder {
 public:
  explicit GlbBuilder(const GlbWriteOptions& options) : options_(options) {
    model_.asset.version = "2.0";
    model_.asset.generator = "skin-es gltf_writer";
    model_.buffers.emplace_back();
  }

  tinygltf::Model build(const Scene& scene) {
    tinygltf::Scene gs;
    gs.name = scene.name;
    for (const SceneObject& obj : scene.objects) gs.nodes.push_back(addObject(obj));
    if (options_.write_camera || scene.camera_from_file)
      gs.nodes.push_back(addCamera(scene.camera));
    Value::Object extras;
    if (!scene.lights.empty()) {
      Value::Array lights;
      for (const DirectionalLight& l : scene.lights) {
        lights.push_back(Value(Value::Object{{"direction", vec3Value(l.direction)},
                                             {"color", vec3Value(l.color)},
                                             {"intensity", number(l.intensity)},
                                             {"casts_shadow", Value(l.casts_shadow)}}));
      }
      extras["skin_lights"] = Value(lights);
    }
    if (!scene.ambient.isZero()) {
      extras["skin_ambient"] =
          Value(Value::Object{{"sky", vec3Value(scene.ambient.sky_irradiance)},
                              {"ground", vec3Value(scene.ambient.ground_irradiance)},
                              {"up", vec3Value(scene.ambient.up)}});
    }
    if (!extras.empty()) gs.extras = Value(extras);
    model_.scenes.push_back(gs);
    model_.defaultScene = 0;
    model_.buffers[0].data = std::move(bytes_);
    return std::move(model_);
  }

 private:
  int addView(const void* data, std::size_t size, int target) {
    while (bytes_.size() % 4 != 0) bytes_.push_back(0);
    tinygltf::BufferView bv;
    bv.buffer = 0;
    bv.byteOffset = bytes_.size();
    bv.byteLength = size;
    bv.target = target;
    const auto* p = static_cast<const std::uint8_t*>(data);
    bytes_.insert(bytes_.end(), p, p + size);
    model_.bufferViews.push_back(bv);
    return static_cast<int>(model_.bufferViews.size() - 1);
  }

  template <typename V>
  int addFloatAccessor(const std::vector<V>& values, int type, bool min_max = false) {
    tinygltf::Accessor acc;
    acc.bufferView =
        addView(values.data(), values.size() * sizeof(V), TINYGLTF_TARGET_ARRAY_BUFFER);
    acc.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    acc.count = values.size();
    acc.type = type;
    if (min_max) {  // glTF requires bounds on POSITION
      acc.minValues.assign(V::length(), std::numeric_limits<double>::max());
      acc.maxValues.assign(V::length(), std::numeric_limits<double>::lowest());
      for (const V& v : values) {
        for (int c = 0; c < V::length(); ++c) {
          acc.minValues[c] = std::min<double>(acc.minValues[c], v[c]);
          acc.maxValues[c] = std::max<double>(acc.maxValues[c], v[c]);
        }
      }
    }
    model_.accessors.push_back(acc);
    return static_cast<int>(model_.accessors.size() - 1);
  }

  int addTexture(const Image& img) {
    if (img.width <= 0 || img.height <= 0 || img.channels < 1 || img.channels > 4 ||
        img.pixels.size() != static_cast<std::size_t>(img.width) * img.height * img.channels) {
      throw std::runtime_error("glb: an image has an inconsistent size (" +
                               std::to_string(img.width) + "x" + std::to_string(img.height) + "x" +
                               std::to_string(img.channels) + ")");
    }
    const std::vector<std::uint8_t> png =
        encodePng(img.width, img.height, img.channels, img.pixels);
    if (png.empty()) {
      throw std::runtime_error("glb: PNG encoding of a " + std::to_string(img.width) + "x" +
                               std::to_string(img.height) + " image failed");
    }
    tinygltf::Image gi;
    gi.mimeType = "image/png";
    gi.bufferView = addView(png.data(), png.size(), 0);
    model_.images.push_back(gi);
    tinygltf::Texture tex;
    tex.source = static_cast<int>(model_.images.size() - 1);
    model_.textures.push_back(tex);
    return static_cast<int>(model_.textures.size() - 1);
  }

  int addMaterial(const Material& m, MeshRole role) {
    tinygltf::Material gm;
    gm.name = m.name;
    gm.pbrMetallicRoughness.baseColorFactor = {m.base_color_factor.r, m.base_color_factor.g,
                                               m.base_color_factor.b, m.base_color_factor.a};
    gm.pbrMetallicRoughness.metallicFactor = 0.0;
    gm.pbrMetallicRoughness.roughnessFactor = m.roughness;
    if (m.base_color) gm.pbrMetallicRoughness.baseColorTexture.index = addTexture(*m.base_color);
    if (m.normal_map) {
      gm.normalTexture.index = addTexture(*m.normal_map);
      gm.normalTexture.scale = m.normal_scale;
    }
    if (m.occlusion_map) {
      gm.occlusionTexture.index = addTexture(*m.occlusion_map);
      gm.occlusionTexture.strength = m.occlusion_strength;
    }
    gm.alphaMode = role == MeshRole::kHair ? "BLEND" : "OPAQUE";
    gm.alphaCutoff = m.alpha_cutoff;
    const char* role_name = role == MeshRole::kSkin   ? "skin"
                            : role == MeshRole::kHair ? "hair"
                                                      : "opaque";
    Value::Object extras{{"skin_role", Value(std::string(role_name))},
                         {"skin_specular_intensity", number(m.specular_intensity)}};
    if (m.specular_map) extras["skin_specular_texture"] = Value(addTexture(*m.specular_map));
    if (m.kernel_size_map) {
      extras["skin_kernel_size_texture"] = Value(addTexture(*m.kernel_size_map));
    }
    gm.extras = Value(extras);
    model_.materials.push_back(gm);
    return static_cast<int>(model_.materials.size() - 1);
  }

  int addObject(const SceneObject& obj) {
    const Mesh& mesh = obj.mesh;
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.attributes["POSITION"] = addFloatAccessor(mesh.positions, TINYGLTF_TYPE_VEC3, true);
    if (!mesh.normals.empty()) {
      prim.attributes["NORMAL"] = addFloatAccessor(mesh.normals, TINYGLTF_TYPE_VEC3);
    }
    if (!mesh.tangents.empty()) {
      prim.attributes["TANGENT"] = addFloatAccessor(mesh.tangents, TINYGLTF_TYPE_VEC4);
    }
    if (!mesh.uv0.empty())
      prim.attributes["TEXCOORD_0"] = addFloatAccessor(mesh.uv0, TINYGLTF_TYPE_VEC2);
    if (!mesh.uv1.empty())
      prim.attributes["TEXCOORD_1"] = addFloatAccessor(mesh.uv1, TINYGLTF_TYPE_VEC2);
    tinygltf::Accessor idx;
    idx.bufferView = addView(mesh.indices.data(), mesh.indices.size() * sizeof(std::uint32_t),
                             TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    idx.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    idx.count = mesh.indices.size();
    idx.type = TINYGLTF_TYPE_SCALAR;
    model_.accessors.push_back(idx);
    prim.indices = static_cast<int>(model_.accessors.size() - 1);
    prim.material = addMaterial(obj.material, obj.role);

    tinygltf::Mesh gm;
    gm.name = mesh.name;
    gm.primitives.push_back(prim);
    model_.meshes.push_back(gm);

    tinygltf::Node node;
    node.name = mesh.name;
    node.mesh = static_cast<int>(model_.meshes.size() - 1);
    if (obj.model != glm::mat4(1.0f)) {
      node.matrix.assign(glm::value_ptr(obj.model), glm::value_ptr(obj.model) + 16);
    }
    model_.nodes.push_back(node);
    return static_cast<int>(model_.nodes.size() - 1);
  }

  int addCamera(const Camera& cam) {
    tinygltf::Camera gc;
    gc.type = "perspective";
    gc.perspective.yfov = cam.vertical_fov_deg * 3.14159265358979323846 / 180.0;
    gc.perspective.znear = cam.near_m;
    gc.perspective.zfar = cam.far_m;
    model_.cameras.push_back(gc);
    tinygltf::Node node;
    node.name = "camera";
    node.camera = static_cast<int>(model_.cameras.size() - 1);
    // A glTF camera looks down its local -Z with +Y up: the inverse of the view matrix.
    const glm::mat4 world = glm::inverse(glm::lookAt(cam.position, cam.target, cam.up));
    node.matrix.assign(glm::value_ptr(world), glm::value_ptr(world) + 16);
    model_.nodes.push_back(node);
    return static_cast<int>(model_.nodes.size() - 1);
  }

  GlbWriteOptions options_;
  tinygltf::Model model_;
  std::vector<std::uint8_t> bytes_;
};

}  // namespace

std::vector<std::uint8_t> encodeGlb(const Scene& scene, const GlbWriteOptions& options) {
  const tinygltf::Model model = GlbBuilder(options).build(scene);
  tinygltf::TinyGLTF gltf;
  std::ostringstream out;
  if (!gltf.WriteGltfSceneToStream(&model, out, false, true)) {
    throw std::runtime_error("glb: tinygltf WriteGltfSceneToStream failed");
  }
  const std::string s = out.str();
  return std::vector<std::uint8_t>(s.begin(), s.end());
}

void writeGlb(const Scene& scene, const std::string& path, const GlbWriteOptions& options) {
  std::vector<std::uint8_t> bytes;
  try {
    bytes = encodeGlb(scene, options);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path + ": cannot create (" + std::strerror(errno) + ")");
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error(path + ": write failed (" + std::strerror(errno) + ")");
}

}  // namespace skin
