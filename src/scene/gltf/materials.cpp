#include "scene/gltf/materials.hpp"

#include <algorithm>

namespace skin::gltf {

namespace {

Image textureImage(const LoadContext& ctx, int texture, const std::string& what) {
  if (texture < 0 || static_cast<std::size_t>(texture) >= ctx.model.textures.size()) {
    ctx.fail(what + " refers to texture " + std::to_string(texture) + ", but the file has " +
             std::to_string(ctx.model.textures.size()));
  }
  const int source = ctx.model.textures[static_cast<std::size_t>(texture)].source;
  if (source < 0 || static_cast<std::size_t>(source) >= ctx.model.images.size()) {
    ctx.fail(what + ": texture " + std::to_string(texture) +
             " has no image source this loader reads (KHR_texture_basisu and EXT_texture_webp " +
             "sources are not supported)");
  }
  const tinygltf::Image& gi = ctx.model.images[static_cast<std::size_t>(source)];
  const std::string name = gi.uri.empty() ? std::string() : " '" + gi.uri + "'";
  if (gi.image.empty()) {
    ctx.fail(what + ": image " + std::to_string(source) + name +
             " could not be loaded (file missing or unreadable)");
  }
  Image img;
  img.width = gi.width;
  img.height = gi.height;
  img.channels = gi.component;
  if (gi.bits != 8 || img.channels < 1 || img.channels > 4 ||
      gi.image.size() != static_cast<std::size_t>(img.width) * img.height * img.channels) {
    ctx.fail(what + ": image " + std::to_string(source) + name + " has an unexpected pixel layout");
  }
  img.pixels = gi.image;
  return img;
}

Image channel(const Image& src, int c) {
  Image out;
  out.width = src.width;
  out.height = src.height;
  out.channels = 1;
  out.pixels.resize(static_cast<std::size_t>(src.width) * src.height);
  const int from = std::min(c, src.channels - 1);
  for (int y = 0; y < src.height; ++y) {
    for (int x = 0; x < src.width; ++x) {
      out.pixels[static_cast<std::size_t>(y) * src.width + x] = src.at(x, y, from);
    }
  }
  return out;
}

void warnTexCoord(LoadContext& ctx, int tex_coord, const std::string& what) {
  if (tex_coord != 0) {
    ctx.warn(what + " uses TEXCOORD_" + std::to_string(tex_coord) +
             "; material textures are sampled with TEXCOORD_0");
  }
}

}  // namespace

std::optional<MeshRole> roleFromExtras(const LoadContext& ctx, const json* object,
                                       const std::string& what) {
  const json* role = member(member(object, "extras"), "skin_role");
  if (!role) return std::nullopt;
  if (role->is_string()) {
    const std::string r = role->get<std::string>();
    if (r == "skin") return MeshRole::kSkin;
    if (r == "hair") return MeshRole::kHair;
    if (r == "opaque") return MeshRole::kOpaque;
  }
  ctx.fail(what + ": extras skin_role is " + role->dump() + ", expected \"skin\", \"hair\" or " +
           "\"opaque\"");
}

Material convertMaterial(LoadContext& ctx, int index) {
  Material mat;
  if (index < 0) return mat;
  if (static_cast<std::size_t>(index) >= ctx.model.materials.size()) {
    ctx.fail("material " + std::to_string(index) + " does not exist (the file has " +
             std::to_string(ctx.model.materials.size()) + ")");
  }
  const tinygltf::Material& gm = ctx.model.materials[static_cast<std::size_t>(index)];
  const std::string where = "material " + std::to_string(index);
  mat.name = gm.name;
  const auto& pbr = gm.pbrMetallicRoughness;
  if (pbr.baseColorFactor.size() == 4) {
    mat.base_color_factor = glm::vec4(pbr.baseColorFactor[0], pbr.baseColorFactor[1],
                                      pbr.baseColorFactor[2], pbr.baseColorFactor[3]);
  }
  if (pbr.baseColorTexture.index >= 0) {
    mat.base_color = textureImage(ctx, pbr.baseColorTexture.index, where + " baseColorTexture");
    warnTexCoord(ctx, pbr.baseColorTexture.texCoord, where + " baseColorTexture");
  }
  mat.roughness = static_cast<float>(std::clamp(pbr.roughnessFactor, 0.0, 1.0));
  if (pbr.metallicRoughnessTexture.index >= 0) {
    const Image mr =
        textureImage(ctx, pbr.metallicRoughnessTexture.index, where + " metallicRoughnessTexture");
    // One roughness per material drives the specular lobe: the mean of the G channel.
    double sum = 0.0;
    const int g = std::min(1, mr.channels - 1);
    for (int y = 0; y < mr.height; ++y) {
      for (int x = 0; x < mr.width; ++x) sum += mr.at(x, y, g);
    }
    mat.roughness *= static_cast<float>(sum / (255.0 * mr.width * mr.height));
  }
  if (gm.normalTexture.index >= 0) {
    mat.normal_map = textureImage(ctx, gm.normalTexture.index, where + " normalTexture");
    mat.normal_scale = static_cast<float>(gm.normalTexture.scale);
    warnTexCoord(ctx, gm.normalTexture.texCoord, where + " normalTexture");
  }
  if (gm.occlusionTexture.index >= 0) {
    mat.occlusion_map = textureImage(ctx, gm.occlusionTexture.index, where + " occlusionTexture");
    mat.occlusion_strength = static_cast<float>(gm.occlusionTexture.strength);
    warnTexCoord(ctx, gm.occlusionTexture.texCoord, where + " occlusionTexture");
  }
  mat.alpha_cutoff = static_cast<float>(gm.alphaCutoff);
  const json* extras = member(ctx.docEntry("materials", index), "extras");
  if (const json* k = member(extras, "skin_kernel_size_texture")) {
    if (!k->is_number_integer())
      ctx.fail(where + ": extras skin_kernel_size_texture is not an index");
    mat.kernel_size_map =
        channel(textureImage(ctx, k->get<int>(), where + " skin_kernel_size_texture"), 0);
  } else if (const json* t = member(member(member(ctx.docEntry("materials", index), "extensions"),
                                           "KHR_materials_diffuse_transmission"),
                                    "diffuseTransmissionTexture")) {
    const json* ti = member(t, "index");
    if (!ti || !ti->is_number_integer()) {
      ctx.fail(where + ": diffuseTransmissionTexture has no texture index");
    }
    mat.kernel_size_map =
        channel(textureImage(ctx, ti->get<int>(), where + " diffuseTransmissionTexture"), 3);
  }
  if (const json* s = member(extras, "skin_specular_texture")) {
    if (!s->is_number_integer()) ctx.fail(where + ": extras skin_specular_texture is not an index");
    mat.specular_map = textureImage(ctx, s->get<int>(), where + " skin_specular_texture");
  }
  if (const json* s = member(extras, "skin_specular_intensity")) {
    if (!s->is_number()) ctx.fail(where + ": extras skin_specular_intensity is not a number");
    mat.specular_intensity = s->get<float>();
  }
  return mat;
}

}  // namespace skin::gltf
