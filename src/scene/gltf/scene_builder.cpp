#include "scene/gltf/scene_builder.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "scene/default_head.hpp"
#include "scene/gltf/accessors.hpp"
#include "scene/gltf/file_io.hpp"
#include "scene/gltf/materials.hpp"
#include "scene/gltf/prescan.hpp"
#include "scene/mesh_tools.hpp"

namespace skin::gltf {

namespace {

constexpr std::size_t kMaxNodeVisits = 100000;

struct Instance {
  int mesh = -1;
  glm::mat4 world{1.0f};
};

// What walking the node tree found: the mesh instances, and the first perspective camera.
struct NodeWalk {
  std::vector<Instance> instances;
  std::size_t visits = 0;
  std::optional<glm::mat4> camera_world;
  int camera_index = -1;
  int scene_index = -1;  // the scene walked, -1 when the file has none
};

glm::mat4 localTransform(const LoadContext& ctx, const tinygltf::Node& node, int index) {
  const std::string where = "node " + std::to_string(index);
  for (const std::vector<double>* v :
       {&node.matrix, &node.translation, &node.rotation, &node.scale}) {
    for (double d : *v) {
      if (!std::isfinite(d)) ctx.fail(where + ": transform holds NaN or infinite values");
    }
  }
  if (!node.matrix.empty()) {
    if (node.matrix.size() != 16) ctx.fail(where + ": matrix must have 16 numbers");
    glm::mat4 m;
    for (int i = 0; i < 16; ++i) glm::value_ptr(m)[i] = static_cast<float>(node.matrix[i]);
    return m;
  }
  glm::mat4 t(1.0f), r(1.0f), s(1.0f);
  if (!node.translation.empty()) {
    if (node.translation.size() != 3) ctx.fail(where + ": translation must have 3 numbers");
    t = glm::translate(glm::mat4(1.0f),
                       glm::vec3(node.translation[0], node.translation[1], node.translation[2]));
  }
  if (!node.rotation.empty()) {
    if (node.rotation.size() != 4) ctx.fail(where + ": rotation must have 4 numbers");
    glm::quat q(static_cast<float>(node.rotation[3]), static_cast<float>(node.rotation[0]),
                static_cast<float>(node.rotation[1]), static_cast<float>(node.rotation[2]));
    if (glm::length(q) < 1e-6f) ctx.fail(where + ": rotation is a zero quaternion");
    r = glm::mat4_cast(glm::normalize(q));
  }
  if (!node.scale.empty()) {
    if (node.scale.size() != 3) ctx.fail(where + ": scale must have 3 numbers");
    s = glm::scale(glm::mat4(1.0f), glm::vec3(node.scale[0], node.scale[1], node.scale[2]));
  }
  return t * r * s;
}

void visitNode(LoadContext& ctx, NodeWalk& walk, int index, const glm::mat4& parent, int depth) {
  if (index < 0 || static_cast<std::size_t>(index) >= ctx.model.nodes.size()) {
    ctx.fail("node " + std::to_string(index) + " does not exist (the file has " +
             std::to_string(ctx.model.nodes.size()) + ")");
  }
  if (depth > kMaxNodeDepth || ++walk.visits > kMaxNodeVisits) {
    ctx.fail("node " + std::to_string(index) + ": hierarchy deeper than " +
             std::to_string(kMaxNodeDepth) + " levels or too many instances (a cycle?)");
  }
  const tinygltf::Node& node = ctx.model.nodes[static_cast<std::size_t>(index)];
  const glm::mat4 world = parent * localTransform(ctx, node, index);
  if (node.mesh >= 0) {
    if (static_cast<std::size_t>(node.mesh) >= ctx.model.meshes.size()) {
      ctx.fail("node " + std::to_string(index) + " refers to mesh " + std::to_string(node.mesh) +
               ", but the file has " + std::to_string(ctx.model.meshes.size()));
    }
    walk.instances.push_back({node.mesh, world});
  }
  if (node.camera >= 0 && !walk.camera_world) {
    if (static_cast<std::size_t>(node.camera) < ctx.model.cameras.size() &&
        ctx.model.cameras[static_cast<std::size_t>(node.camera)].type == "perspective") {
      walk.camera_world = world;
      walk.camera_index = node.camera;
    } else {
      ctx.warn("node " + std::to_string(index) + ": camera " + std::to_string(node.camera) +
               " is not a perspective camera; ignored");
    }
  }
  for (int child : node.children) visitNode(ctx, walk, child, world, depth + 1);
}

NodeWalk collectInstances(LoadContext& ctx) {
  NodeWalk walk;
  int scene = ctx.model.defaultScene;
  if (scene >= static_cast<int>(ctx.model.scenes.size())) {
    ctx.fail("default scene " + std::to_string(scene) + " does not exist");
  }
  if (scene < 0 && !ctx.model.scenes.empty()) scene = 0;
  walk.scene_index = scene;
  if (scene >= 0) {
    for (int root : ctx.model.scenes[static_cast<std::size_t>(scene)].nodes) {
      visitNode(ctx, walk, root, glm::mat4(1.0f), 0);
    }
    return walk;
  }
  // No scene: every node nobody lists as a child is a root; no nodes: every mesh once.
  std::vector<bool> is_child(ctx.model.nodes.size(), false);
  for (const tinygltf::Node& n : ctx.model.nodes) {
    for (int c : n.children) {
      if (c >= 0 && static_cast<std::size_t>(c) < is_child.size()) {
        is_child[static_cast<std::size_t>(c)] = true;
      }
    }
  }
  for (std::size_t i = 0; i < ctx.model.nodes.size(); ++i) {
    if (!is_child[i]) visitNode(ctx, walk, static_cast<int>(i), glm::mat4(1.0f), 0);
  }
  if (ctx.model.nodes.empty()) {
    for (std::size_t i = 0; i < ctx.model.meshes.size(); ++i) {
      walk.instances.push_back({static_cast<int>(i), glm::mat4(1.0f)});
    }
  }
  return walk;
}

// See "Light-map UVs" in the header. `set` is the TEXCOORD set the unwrap came from.
void remapLightMapUvs(LoadContext& ctx, const PrimitiveMesh& pm, Mesh& m, const std::string& where,
                      int set) {
  std::vector<glm::vec2> remapped = m.lightMapUv();
  const UvRange was = remapUvsIntoUnitSquare(remapped);
  const std::optional<UvOverlap> overlap = measureUvOverlap(remapped, m.indices);
  std::ostringstream msg;
  msg << where << " (skin): accessor " << pm.uv_accessor[set] << " (TEXCOORD_" << set << ") spans ("
      << was.min.x << ", " << was.min.y << ")..(" << was.max.x << ", " << was.max.y
      << "), outside [0,1]: remapped into [0,1] for the light map; material "
      << "textures keep the original UVs";
  if (!overlap) msg << " (overlaps not checked: the unwrap is too large for the quick check)";
  ctx.warn(msg.str());
  if (overlap && overlap->overlapping_texels > 0) {
    std::ostringstream o;
    o.precision(3);
    o << where << " (skin): the remapped light-map charts overlap: "
      << 100.0 * static_cast<double>(overlap->overlapping_texels) /
             static_cast<double>(overlap->covered_texels)
      << "% of the covered light-map texels are covered more than once, so those surfaces "
      << "share irradiance (a TEXCOORD_1 unwrap without overlaps avoids it)";
    ctx.warn(o.str());
  }
  m.uv1 = std::move(remapped);
}

void finishObject(LoadContext& ctx, const PrimitiveMesh& pm, SceneObject& obj) {
  const std::string where =
      "mesh " + std::to_string(pm.mesh_index) + " primitive " + std::to_string(pm.primitive_index);
  Mesh& m = obj.mesh.edit();
  if (obj.role == MeshRole::kSkin) {
    const int set = m.uv1.empty() ? 0 : 1;
    if (m.lightMapUv().empty()) {
      // Pre-integrated skin needs no light map, so only --strict (LoadOptions::strict) refuses.
      if (ctx.options.strict) {
        ctx.fail(where +
                 " (skin): no TEXCOORD_0: texture-space rendering needs a UV unwrap (mark "
                 "it \"opaque\" with extras skin_role or the side-car if it is not skin)");
      }
      ctx.warn(where +
               " (skin): no TEXCOORD_0/TEXCOORD_1: no light-map unwrap, drawn with the "
               "pre-integrated technique");
    }
    if (ctx.options.light_map_uvs == LightMapUvPolicy::kRemap &&
        firstUvOutsideUnitSquare(m.lightMapUv())) {
      remapLightMapUvs(ctx, pm, m, where, set);
    }
    // Still outside: the policy is kReject, or every UV is the same point (nothing to fit).
    if (const auto bad = firstUvOutsideUnitSquare(m.lightMapUv())) {
      const glm::vec2 uv = m.lightMapUv()[*bad];
      std::ostringstream msg;
      msg << where << " (skin): accessor " << pm.uv_accessor[set] << " (TEXCOORD_" << set
          << ") vertex " << *bad << " has UV (" << uv.x << ", " << uv.y
          << ") outside [0,1]: the light-map unwrap must lie inside the atlas";
      ctx.fail(msg.str());
    }
  }
  if (m.normals.empty()) {
    computeSmoothNormals(m);
  } else if (!normalizeNormals(m.normals)) {
    ctx.warn(where + ": zero-length normals in the file; computed smooth normals instead");
    computeSmoothNormals(m);
  }
  if (!m.tangents.empty()) {
    for (glm::vec4& t : m.tangents) {
      glm::vec3 xyz(t);
      const float len = glm::length(xyz);
      xyz = len > 1e-8f ? xyz / len : glm::vec3(1.0f, 0.0f, 0.0f);
      t = glm::vec4(xyz, t.w < 0.0f ? -1.0f : 1.0f);
    }
  } else if (obj.material.normal_map) {
    if (m.uv0.empty()) {
      ctx.warn(where +
               ": material has a normal map but the mesh has no TEXCOORD_0; normal map "
               "ignored");
      obj.material.normal_map.reset();
    } else {
      computeTangents(m, m.uv0);
    }
  }
}

// defaultLightRig() is given for a camera on +Z looking down -Z; turned with the actual
// camera, the key light still comes from the viewer's upper left front (a file's camera
// may look from any side; for a framed camera the turn is the identity).
std::vector<DirectionalLight> cameraRelativeRig(const Camera& cam) {
  std::vector<DirectionalLight> rig = defaultLightRig();
  const glm::vec3 back = glm::normalize(cam.position - cam.target);
  const glm::vec3 side = glm::cross(cam.up, back);
  if (!std::isfinite(back.x + back.y + back.z) || !(glm::length(side) > 1e-6f)) return rig;
  const glm::vec3 right = glm::normalize(side);
  const glm::vec3 up = glm::cross(back, right);
  for (DirectionalLight& l : rig) {
    const glm::vec3 d = l.direction;
    l.direction = glm::normalize(d.x * right + d.y * up + d.z * back);
  }
  return rig;
}

// Scene extras {"skin_lights": [...]}, as gltf_writer writes them.
void readLights(const LoadContext& ctx, int scene_index, Scene& scene) {
  const json* lights = member(member(ctx.docEntry("scenes", scene_index), "extras"), "skin_lights");
  if (!lights) return;
  const std::string where = "scene " + std::to_string(scene_index) + " extras skin_lights";
  if (!lights->is_array()) ctx.fail(where + " is not an array");
  const auto vec3 = [&](const json* j, glm::vec3 fallback) {
    if (!j) return fallback;
    if (!j->is_array() || j->size() != 3 || !(*j)[0].is_number() || !(*j)[1].is_number() ||
        !(*j)[2].is_number()) {
      ctx.fail(where + ": expected an array of 3 numbers, got " + j->dump());
    }
    return glm::vec3((*j)[0].get<float>(), (*j)[1].get<float>(), (*j)[2].get<float>());
  };
  for (const json& l : *lights) {
    DirectionalLight light;
    light.direction = vec3(member(&l, "direction"), light.direction);
    light.color = vec3(member(&l, "color"), light.color);
    if (const json* i = member(&l, "intensity"); i && i->is_number()) {
      light.intensity = i->get<float>();
    }
    if (const json* c = member(&l, "casts_shadow"); c && c->is_boolean()) {
      light.casts_shadow = c->get<bool>();
    }
    const float len = glm::length(light.direction);
    if (!(len > 0.0f) || !std::isfinite(len)) ctx.fail(where + ": zero or invalid direction");
    light.direction /= len;
    scene.lights.push_back(light);
  }
}

// Scene extras {"skin_ambient": {"sky": [r,g,b], "ground": [r,g,b], "up": [x,y,z]}}, as
// gltf_writer writes it: irradiance per channel finite and >= 0, up a non-zero direction.
void readAmbient(const LoadContext& ctx, int scene_index, Scene& scene) {
  const json* ambient =
      member(member(ctx.docEntry("scenes", scene_index), "extras"), "skin_ambient");
  if (!ambient) return;
  const std::string where = "scene " + std::to_string(scene_index) + " extras skin_ambient";
  if (!ambient->is_object()) ctx.fail(where + " is not an object");
  const auto vec3 = [&](const char* name, glm::vec3 fallback, bool irradiance) {
    const json* j = member(ambient, name);
    if (!j) return fallback;
    if (!j->is_array() || j->size() != 3 || !(*j)[0].is_number() || !(*j)[1].is_number() ||
        !(*j)[2].is_number()) {
      ctx.fail(where + "." + name + ": expected an array of 3 numbers, got " + j->dump());
    }
    const glm::vec3 v((*j)[0].get<float>(), (*j)[1].get<float>(), (*j)[2].get<float>());
    if (!std::isfinite(v.x + v.y + v.z) || (irradiance && (v.x < 0 || v.y < 0 || v.z < 0))) {
      ctx.fail(where + "." + name + ": expected finite" + (irradiance ? ", non-negative" : "") +
               " numbers, got " + j->dump());
    }
    return v;
  };
  AmbientLight a;
  a.sky_irradiance = vec3("sky", a.sky_irradiance, true);
  a.ground_irradiance = vec3("ground", a.ground_irradiance, true);
  const glm::vec3 up = vec3("up", a.up, false);
  if (!(glm::length(up) > 0.0f)) ctx.fail(where + ".up: zero direction");
  a.up = glm::normalize(up);
  scene.ambient = a;
}

// Returns the scale applied, 1 when none.
float applyUnits(LoadContext& ctx, Scene& scene) {
  const Bounds b = worldBounds(scene);
  const glm::vec3 size = b.max - b.min;
  const float extent = std::max(size.x, std::max(size.y, size.z));
  if (!(extent > 0.0f)) ctx.fail("the scene has zero extent");
  if (ctx.options.unit_policy == UnitPolicy::kKeep ||
      (extent >= ctx.options.min_extent_m && extent <= ctx.options.max_extent_m)) {
    return 1.0f;
  }
  std::ostringstream msg;
  msg << "the scene is " << extent << " m across, outside " << ctx.options.min_extent_m << ".."
      << ctx.options.max_extent_m << " m for a head (authored in other units?)";
  if (ctx.options.unit_policy == UnitPolicy::kReject) ctx.fail(msg.str());
  // Authored in cm, mm, dm...: the power of ten that makes it head-sized (0.1..0.5 m).
  // Otherwise the units are arbitrary (the LeePerrySmith scan is 8.6 units across): scale
  // it to a nominal 0.25 m head.
  float scale = 0.0f;
  for (int k : {1, -1, 2, -2, 3, -3}) {
    const float candidate = std::pow(10.0f, static_cast<float>(k));
    if (extent * candidate >= 0.1f && extent * candidate <= 0.5f) {
      scale = candidate;
      break;
    }
  }
  if (scale == 0.0f) {
    scale = 0.25f / extent;
    msg << ", not a power of ten from a head's size";
  }
  msg << ": rescaled by " << scale << " to " << extent * scale << " m";
  ctx.warn(msg.str());
  const glm::mat4 s = glm::scale(glm::mat4(1.0f), glm::vec3(scale));
  for (SceneObject& o : scene.objects) o.model = s * o.model;
  return scale;
}

void applyCamera(LoadContext& ctx, const NodeWalk& walk, float unit_scale, Scene& scene) {
  if (!walk.camera_world) return;
  const tinygltf::PerspectiveCamera& pc =
      ctx.model.cameras[static_cast<std::size_t>(walk.camera_index)].perspective;
  const glm::mat4 world = glm::scale(glm::mat4(1.0f), glm::vec3(unit_scale)) * *walk.camera_world;
  Camera& cam = scene.camera;
  cam.position = glm::vec3(world * glm::vec4(0, 0, 0, 1));
  const glm::vec3 forward = glm::normalize(glm::vec3(world * glm::vec4(0, 0, -1, 0)));
  const glm::vec3 up = glm::normalize(glm::vec3(world * glm::vec4(0, 1, 0, 0)));
  if (!std::isfinite(forward.x + forward.y + forward.z + up.x + up.y + up.z) || !(pc.yfov > 0.0) ||
      !(pc.znear > 0.0)) {
    ctx.warn("camera " + std::to_string(walk.camera_index) +
             " is degenerate; framing the bounds instead");
    return;
  }
  const Bounds b = worldBounds(scene);
  float distance = glm::dot(b.center() - cam.position, forward);
  if (!(distance > 0.0f)) distance = std::max(b.radius(), 0.1f);
  cam.target = cam.position + forward * distance;
  cam.up = up;
  cam.vertical_fov_deg = static_cast<float>(pc.yfov * 180.0 / 3.14159265358979323846);
  cam.near_m = static_cast<float>(pc.znear) * unit_scale;
  cam.far_m = pc.zfar > pc.znear ? static_cast<float>(pc.zfar) * unit_scale
                                 : std::max(cam.near_m * 1000.0f, distance * 10.0f);
  scene.camera_from_file = true;
}

}  // namespace

Scene buildScene(LoadContext& ctx, SidecarApplier& sidecar) {
  const NodeWalk walk = collectInstances(ctx);
  Scene scene;
  scene.name = stemOf(ctx.file);
  std::map<int, std::vector<PrimitiveMesh>> meshes;
  std::map<int, Material> materials;
  // Every instance of a primitive shares one finished object (its mesh data included): decoded,
  // role-resolved, remapped and checked once, whatever the number of nodes that place it.
  std::map<std::pair<int, int>, SceneObject> finished;
  for (const Instance& inst : walk.instances) {
    auto it = meshes.find(inst.mesh);
    if (it == meshes.end()) it = meshes.emplace(inst.mesh, convertMesh(ctx, inst.mesh)).first;
    for (PrimitiveMesh& pm : it->second) {
      const std::pair<int, int> key{pm.mesh_index, pm.primitive_index};
      auto fit = finished.find(key);
      if (fit == finished.end()) {
        auto mit = materials.find(pm.material);
        if (mit == materials.end()) {
          mit = materials.emplace(pm.material, convertMaterial(ctx, pm.material)).first;
        }
        SceneObject obj;
        obj.mesh = std::move(pm.mesh);  // the only copy from here on
        obj.material = mit->second;
        const std::string alpha =
            pm.material >= 0 ? ctx.model.materials[static_cast<std::size_t>(pm.material)].alphaMode
                             : "OPAQUE";
        obj.role = alpha == "BLEND" || alpha == "MASK" ? MeshRole::kHair : MeshRole::kSkin;
        const std::string mesh_what = "mesh " + std::to_string(pm.mesh_index);
        if (auto r = roleFromExtras(ctx, ctx.docEntry("meshes", pm.mesh_index), mesh_what)) {
          obj.role = *r;
        }
        if (auto r = roleFromExtras(ctx, ctx.docEntry("materials", pm.material),
                                    "material " + std::to_string(pm.material))) {
          obj.role = *r;
        }
        sidecar.apply(ctx.model.meshes[static_cast<std::size_t>(pm.mesh_index)].name, obj);
        finishObject(ctx, pm, obj);
        fit = finished.emplace(key, std::move(obj)).first;
      }
      SceneObject obj = fit->second;
      obj.model = inst.world;
      scene.objects.push_back(std::move(obj));
    }
  }
  if (scene.objects.empty()) ctx.fail("no triangle meshes in the scene to render");
  sidecar.warnUnused(ctx.file, &ctx.warnings);
  const float unit_scale = applyUnits(ctx, scene);
  applyCamera(ctx, walk, unit_scale, scene);
  if (!scene.camera_from_file) {
    scene.camera = frameBounds(worldBounds(scene), Camera{}.vertical_fov_deg, 1.0f);
  }
  readLights(ctx, walk.scene_index, scene);
  if (scene.lights.empty()) {
    scene.lights = cameraRelativeRig(scene.camera);
    // Not turned with the camera: glTF's +Y is up, so the sky stays above the file's world
    // whichever way its camera looks. Files with lights of their own bring no ambient.
    scene.ambient = defaultAmbientLight();
  }
  readAmbient(ctx, walk.scene_index, scene);  // a file's own ambient wins
  return scene;
}

}  // namespace skin::gltf
