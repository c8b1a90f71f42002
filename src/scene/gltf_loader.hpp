// glTF 2.0 (.gltf with external or embedded buffers, and .glb) → skin::Scene.
//
// Errors: every function here throws skin::InputError with one line of the form
//   "<file>: <object>: <what is wrong>", e.g.
//   "head.glb: mesh 0 primitive 1: accessor 3 (POSITION) reads past the end of buffer view 2".
// Anything the loader could fix goes into LoadResult::warnings, one line each.
//
// Roles (which meshes get the texture-space passes), most specific wins:
//   1. the side-car's "materials" entry for the primitive's material name (or "*"),
//   2. the side-car's "meshes" entry for the mesh name (or "*"),
//   3. material extras {"skin_role": "skin"|"hair"|"opaque"},
//   4. mesh extras {"skin_role": ...},
//   5. default: alphaMode BLEND or MASK is hair, everything else is skin.
//
// Side-car (`LoadOptions::sidecar_path`, else `<file>.skin.json`, else `<stem>.skin.json`
// next to the file), for files that do not say what their parts are or keep their maps
// outside (the LeePerrySmith scan):
//   { "meshes":    { "<mesh name>|*":     { "role": "opaque" } },
//     "materials": { "<material name>|*": { "role": "skin",
//                    "base_color": "Map-COL.jpg", "normal": "normal.jpg",
//                    "normal_scale": 1.0, "specular": "Map-SPEC.jpg",
//                    "kernel_size": "kernel.png", "occlusion": "ao.png",
//                    "roughness": 0.5, "specular_intensity": 0.028, "flip_y": true } } }
// Image paths are relative to the side-car's folder (or absolute); "meshes" entries take
// the same keys as "materials". glTF UVs address an image with v = 0 at its top row; maps
// made for OpenGL-convention UVs (v = 0 at the bottom row, what three.js's TextureLoader
// assumes with its default flipY) need "flip_y": true, which flips that entry's images
// top to bottom on load. The LeePerrySmith maps are such maps: its users load them with
// TextureLoader, and unflipped the lips land on the chin.
//
// Materials: base colour pixels stay 8-bit sRGB (the renderer decodes on the GPU);
// roughness = roughnessFactor × the mean of the metallic-roughness texture's G channel.
// Kernel-size map: material extras {"skin_kernel_size_texture": <texture index>} (red
// channel), else KHR_materials_diffuse_transmission's diffuseTransmissionTexture (its A
// channel, copied into a one-channel image), else none. Specular map: material extras
// {"skin_specular_texture": <texture index>}, {"skin_specular_intensity": x}.
//
// Geometry: TRIANGLES only (other modes are skipped with a warning; an error when nothing
// is left). Zero-area triangles are dropped with a warning; an error when a primitive has
// only those. A skin mesh's light-map unwrap is TEXCOORD_1, else TEXCOORD_0, and must be
// finite. A skin mesh with neither is kept with a warning (the renderer draws it with the
// pre-integrated technique, which needs no light map), unless LoadOptions::strict refuses it.
// Missing normals are computed (angle-weighted); missing tangents are computed when the
// material has a normal map (Lengyel, see mesh_tools.hpp).
//
// Light-map UVs outside [0,1] (LightMapUvPolicy::kRemap, the default): the unwrap's bounding
// box is fitted into [0,1] uniformly and kept as the light-map set (Mesh::uv1), with a
// warning naming the accessor; material textures keep sampling TEXCOORD_0 as authored, so
// tiling still tiles. A linear remap keeps overlaps the UVs had: tiled UVs usually reuse one
// tile for several faces, and those faces then share light-map texels (their irradiance
// mixes). A second warning says so, from a 256² texel-centre raster of the remapped unwrap;
// on very large unwraps (over 16M texel tests) the check is skipped and the first warning
// says that. kReject refuses such a file instead.
//
// Camera and lights: with no (usable) perspective camera in the file, the camera frames the
// scene's bounds (frameBounds in mesh_tools.hpp, 30° vertical, fitted for aspect 1 so any
// landscape frame holds the whole bounding sphere) and camera_from_file stays false. With no
// lights in the file (scene extras skin_lights), the scene gets defaultLightRig() turned
// with the camera: the rig is given for a camera on +Z, so a file's camera looking from
// elsewhere still sees the key light from its upper left front. It also gets the rig's sky and
// ground, defaultAmbientLight(), with the sky along glTF's +Y whatever the camera. A file that
// brings its own lights keeps a zero ambient: its lights are all the light there is.
//
// Memory budget (checked on the JSON before tinygltf or the loader allocate by what the file
// declares, and on each image's header before it is decoded): the sum of
//   - the file itself and its JSON as two parsed trees (ours and tinygltf's), counted as
//     3 bytes per byte of string text and 64 per byte of everything else,
//   - tinygltf's objects (nodes, meshes, primitives, accessors, materials... × their sizes),
//   - every buffer's byteLength,
//   - every instanced triangle primitive as Mesh stores it (positions, normals — computed
//     when absent —, tangents when present or needed, UV sets, 32-bit indices), once: every
//     instance's SceneObject shares the one decoded mesh (SharedMesh in scene.hpp, and one GPU
//     buffer for it), and each object adds at most 1 KiB of its own. Accessors count by their
//     declared count whether they have a buffer view or are zero-filled;
//   - every image a used material references, width × height × channels from its header,
//     once for tinygltf's decoded copy and once per material, per primitive and per object
//     holding it (a material's images are copied into each object).
//     Images no used material references are not decoded at all.
// over `memory_budget_bytes`: one line naming the largest item and the budget. The default
// budget is a quarter of MemTotal in /proc/meminfo, read at run time (512 MiB when that cannot
// be read); the command line's --memory-budget MB replaces it (setLoadDefaults below).
// The node tree is walked on the JSON first, without recursion: more than max_nodes nodes,
// a node with two parents (or in a cycle), a hierarchy deeper than 64 levels, or more than
// max_scene_objects objects (instances × triangle primitives) is refused there.
//
// Files outside the model's folder: buffer and image URIs are URL-decoded, then refused when
// they are absolute, name a scheme (file:, http:...), or resolve (symlinks included) outside
// the model's folder and the asset roots; data: URIs must be base64 that decodes. The
// side-car's image paths follow the same rule relative to the side-car's folder.
//
// Units: a scene whose largest extent is outside [min_extent_m, max_extent_m] was authored
// in other units; it is rescaled (warning) or refused (UnitPolicy): by the power of ten
// that makes it 0.1..0.5 m across (cm, mm), else to a nominal 0.25 m.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "scene/input_error.hpp"
#include "scene/scene.hpp"

namespace skin {

enum class UnitPolicy { kRescale, kReject, kKeep };

// What the command line sets for every load of the process (--memory-budget, --asset-root);
// a LoadOptions{} starts from it. Set once, before the first load.
struct LoadDefaults {
  std::size_t memory_budget_bytes = 0;  // 0: a quarter of MemTotal (see "Memory budget")
  std::vector<std::string> asset_roots;
  bool strict = false;  // --strict
};
void setLoadDefaults(LoadDefaults defaults);
const LoadDefaults& loadDefaults();
// The budget a LoadOptions{} gets: LoadDefaults' when set, else MemTotal / 4, else 512 MiB.
std::size_t defaultMemoryBudgetBytes();
// MemTotal / 4 from /proc/meminfo, nullopt when it cannot be read.
std::optional<std::size_t> memTotalQuarterBytes();
constexpr std::size_t kFallbackMemoryBudgetBytes = std::size_t{512} << 20;
enum class LightMapUvPolicy { kRemap, kReject };

struct LoadOptions {
  std::string sidecar_path;  // empty: look next to the file
  bool use_sidecar = true;
  UnitPolicy unit_policy = UnitPolicy::kRescale;
  float min_extent_m = 0.02f;
  float max_extent_m = 3.0f;
  // Limits checked before anything is allocated.
  std::size_t max_file_bytes = std::size_t{1} << 30;
  std::size_t max_vertices = 50'000'000;         // per primitive
  std::size_t max_accessor_count = 150'000'000;  // any accessor (indices included)
  std::size_t max_image_pixels = 16384u * 16384u;
  // What to do with a skin mesh whose light-map UVs leave [0,1] (tiling UVs, as most sample
  // models have): see "Light-map UVs" above.
  LightMapUvPolicy light_map_uvs = LightMapUvPolicy::kRemap;
  // False: external buffers and images are refused (the fuzzer must not read the disk).
  bool allow_external_files = true;
  // See "Memory budget" above.
  std::size_t memory_budget_bytes = defaultMemoryBudgetBytes();
  std::size_t max_nodes = 100'000;
  std::size_t max_scene_objects = 10'000;  // instances × triangle primitives
  // Folders besides the model's (and the side-car's) that URIs and side-car paths may reach.
  std::vector<std::string> asset_roots = loadDefaults().asset_roots;
  // Refuse what the loader would otherwise accept with a warning and draw another way: a skin
  // mesh without a light-map unwrap (see "Geometry" above).
  bool strict = loadDefaults().strict;
};

struct LoadResult {
  Scene scene;
  std::vector<std::string> warnings;
};

LoadResult loadGltfScene(const std::string& path, const LoadOptions& options = {});

// `display_name` names the input in messages; external URIs resolve against `base_dir`.
// The format (GLB or JSON) is told by the GLB magic, not by the name.
LoadResult loadGltfSceneFromMemory(const std::uint8_t* data, std::size_t size,
                                   const std::string& display_name, const std::string& base_dir,
                                   const LoadOptions& options = {});

std::string toString(MeshRole role);

}  // namespace skin
