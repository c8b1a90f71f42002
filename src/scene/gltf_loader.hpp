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
//                    "roughness": 0.5, "specular_intensity": 0.028 } } }
// Image paths are relative to the side-car's folder (or absolute); "meshes" entries take
// the same keys as "materials".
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
// only those. The light-map unwrap (TEXCOORD_1, else TEXCOORD_0) of a skin mesh must exist
// and lie in [0,1]. Missing normals are computed (angle-weighted); missing tangents are
// computed when the material has a normal map (Lengyel, see mesh_tools.hpp).
//
// Units: a scene whose largest extent is outside [min_extent_m, max_extent_m] was authored
// in other units; it is rescaled (warning) or refused (UnitPolicy): by the power of ten
// that makes it 0.1..0.5 m across (cm, mm), else to a nominal 0.25 m.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "scene/input_error.hpp"
#include "scene/scene.hpp"

namespace skin {

enum class UnitPolicy { kRescale, kReject, kKeep };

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
  // A skin mesh whose light-map UVs leave [0,1] (tiling UVs) is refused; true remaps the
  // UV bounds into [0,1] as TEXCOORD_1 instead, with a warning.
  bool remap_light_map_uvs = false;
  // False: external buffers and images are refused (the fuzzer must not read the disk).
  bool allow_external_files = true;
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
