#include "scene/gltf/accessors.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>

#include "base/checked_arithmetic.hpp"
#include "scene/gltf/accessor_bounds.hpp"
#include "scene/mesh_tools.hpp"

namespace skin::gltf {

namespace {

double readComponent(const std::uint8_t* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      std::int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      std::uint8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? v / 255.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return normalized ? v / 4294967295.0 : v;
    }
    default: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
}

int componentSize(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

const char* typeName(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    default:
      return "a matrix or unknown type";
  }
}

// Start of `count` elements of `elem` bytes, `stride` apart, at `offset` in buffer view
// `view`, after checking the view lies in its buffer and the elements lie in the view.
const std::uint8_t* viewBytes(const LoadContext& ctx, int view, std::size_t offset,
                              std::size_t stride, std::size_t count, std::size_t elem,
                              const std::string& what) {
  if (view < 0 || static_cast<std::size_t>(view) >= ctx.model.bufferViews.size()) {
    ctx.fail(what + " refers to buffer view " + std::to_string(view) + ", but the file has " +
             std::to_string(ctx.model.bufferViews.size()));
  }
  const tinygltf::BufferView& bv = ctx.model.bufferViews[static_cast<std::size_t>(view)];
  if (bv.buffer < 0 || static_cast<std::size_t>(bv.buffer) >= ctx.model.buffers.size()) {
    ctx.fail("buffer view " + std::to_string(view) + " refers to buffer " +
             std::to_string(bv.buffer) + ", but the file has " +
             std::to_string(ctx.model.buffers.size()));
  }
  const std::size_t buffer_size =
      ctx.model.buffers[static_cast<std::size_t>(bv.buffer)].data.size();
  if (!viewFitsInBuffer<std::size_t>(buffer_size, bv.byteOffset, bv.byteLength)) {
    ctx.fail("buffer view " + std::to_string(view) + " (offset " + std::to_string(bv.byteOffset) +
             ", length " + std::to_string(bv.byteLength) + ") lies outside buffer " +
             std::to_string(bv.buffer) + " (" + std::to_string(buffer_size) + " bytes)");
  }
  if (count > 0 && !elementsFitInView<std::size_t>(bv.byteLength, offset, stride, count, elem)) {
    const std::optional<std::size_t> end = elementsEnd<std::size_t>(offset, stride, count, elem);
    ctx.fail(what + " reads past the end of buffer view " + std::to_string(view) + " (needs " +
             (end ? std::to_string(*end) : std::string("more than SIZE_MAX")) +
             " bytes, the view has " + std::to_string(bv.byteLength) + ")");
  }
  return ctx.model.buffers[static_cast<std::size_t>(bv.buffer)].data.data() + bv.byteOffset +
         offset;
}

template <typename T>
void applySparse(const LoadContext& ctx, const tinygltf::Accessor& acc, const std::string& what,
                 std::size_t ncomp, int csize, std::vector<T>& out) {
  const int count = acc.sparse.count;
  if (count < 1 || static_cast<std::size_t>(count) > acc.count) {
    ctx.fail(what + ": sparse count " + std::to_string(count) + " is not within 1.." +
             std::to_string(acc.count));
  }
  const int itype = acc.sparse.indices.componentType;
  const int isize = componentSize(itype);
  if (isize == 0 || itype == TINYGLTF_COMPONENT_TYPE_FLOAT ||
      itype == TINYGLTF_COMPONENT_TYPE_BYTE || itype == TINYGLTF_COMPONENT_TYPE_SHORT) {
    ctx.fail(what + ": sparse indices must be unsigned byte, short or int");
  }
  if (acc.sparse.indices.byteOffset < 0 || acc.sparse.values.byteOffset < 0) {
    ctx.fail(what + ": negative sparse byteOffset");
  }
  const std::size_t n = static_cast<std::size_t>(count);
  const std::size_t elem = ncomp * static_cast<std::size_t>(csize);
  const std::uint8_t* indices = viewBytes(
      ctx, acc.sparse.indices.bufferView, static_cast<std::size_t>(acc.sparse.indices.byteOffset),
      static_cast<std::size_t>(isize), n, static_cast<std::size_t>(isize),
      what + " sparse indices");
  const std::uint8_t* values = viewBytes(ctx, acc.sparse.values.bufferView,
                                         static_cast<std::size_t>(acc.sparse.values.byteOffset),
                                         elem, n, elem, what + " sparse values");
  for (std::size_t k = 0; k < n; ++k) {
    const double target = readComponent(indices + k * isize, itype, false);
    if (target >= static_cast<double>(acc.count)) {
      ctx.fail(what + ": sparse index " + std::to_string(static_cast<std::uint64_t>(target)) +
               " (entry " + std::to_string(k) + ") is past the accessor count " +
               std::to_string(acc.count));
    }
    const std::size_t t = static_cast<std::size_t>(target);
    for (std::size_t c = 0; c < ncomp; ++c) {
      out[t * ncomp + c] = static_cast<T>(
          readComponent(values + k * elem + c * csize, acc.componentType, acc.normalized));
    }
  }
}

// The accessor's elements as `T`, component by component, sparse substitution applied.
template <typename T>
std::vector<T> readAccessor(const LoadContext& ctx, int index, const std::string& where,
                            const std::string& semantic, int want_type, bool integer_only) {
  if (index < 0 || static_cast<std::size_t>(index) >= ctx.model.accessors.size()) {
    ctx.fail(where + ": " + semantic + " refers to accessor " + std::to_string(index) +
             ", but the file has " + std::to_string(ctx.model.accessors.size()));
  }
  const tinygltf::Accessor& acc = ctx.model.accessors[static_cast<std::size_t>(index)];
  const std::string what = where + ": accessor " + std::to_string(index) + " (" + semantic + ")";
  if (acc.type != want_type) {
    ctx.fail(what + " has type " + typeName(acc.type) + ", expected " + typeName(want_type));
  }
  const int csize = componentSize(acc.componentType);
  if (csize == 0)
    ctx.fail(what + " has unknown component type " + std::to_string(acc.componentType));
  if (integer_only && (acc.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT || acc.normalized ||
                       acc.componentType == TINYGLTF_COMPONENT_TYPE_BYTE ||
                       acc.componentType == TINYGLTF_COMPONENT_TYPE_SHORT)) {
    ctx.fail(what + " must be unsigned byte, short or int, not normalized");
  }
  if (acc.count == 0) ctx.fail(what + " is empty");
  if (acc.count > ctx.options.max_accessor_count) {
    ctx.fail(what + " count " + std::to_string(acc.count) + " is over the limit of " +
             std::to_string(ctx.options.max_accessor_count));
  }
  const std::size_t ncomp = static_cast<std::size_t>(
      tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(acc.type)));
  const std::size_t elem = ncomp * static_cast<std::size_t>(csize);
  const std::optional<std::size_t> n_values = checkedMul<std::size_t>(acc.count, ncomp);
  if (!n_values) {
    ctx.fail(what + " count " + std::to_string(acc.count) + " times " + std::to_string(ncomp) +
             " components does not fit in this machine's sizes");
  }
  std::vector<T> out;
  if (acc.bufferView >= 0) {
    const std::size_t view_stride =
        static_cast<std::size_t>(acc.bufferView) < ctx.model.bufferViews.size()
            ? ctx.model.bufferViews[static_cast<std::size_t>(acc.bufferView)].byteStride
            : 0;
    const std::size_t stride = view_stride == 0 ? elem : view_stride;
    if (stride < elem || stride > 252 || stride % static_cast<std::size_t>(csize) != 0) {
      ctx.fail(what + ": byte stride " + std::to_string(stride) + " is invalid for " +
               std::to_string(elem) + "-byte elements");
    }
    const std::uint8_t* base =
        viewBytes(ctx, acc.bufferView, acc.byteOffset, stride, acc.count, elem, what);
    out.resize(*n_values);
    for (std::size_t i = 0; i < acc.count; ++i) {
      for (std::size_t c = 0; c < ncomp; ++c) {
        out[i * ncomp + c] = static_cast<T>(
            readComponent(base + i * stride + c * csize, acc.componentType, acc.normalized));
      }
    }
  } else {
    out.assign(*n_values, T{0});  // glTF: no buffer view means zeros (+ sparse)
  }
  if (acc.sparse.isSparse) applySparse(ctx, acc, what, ncomp, csize, out);
  return out;
}

template <typename V>
std::vector<V> readVectors(const LoadContext& ctx, int index, const std::string& where,
                           const std::string& semantic, int want_type) {
  const std::vector<float> flat =
      readAccessor<float>(ctx, index, where, semantic, want_type, false);
  const std::size_t n = static_cast<std::size_t>(V::length());
  std::vector<V> out(flat.size() / n);
  for (std::size_t i = 0; i < out.size(); ++i) {
    for (std::size_t c = 0; c < n; ++c) out[i][static_cast<int>(c)] = flat[i * n + c];
  }
  for (std::size_t i = 0; i < flat.size(); ++i) {
    if (!std::isfinite(flat[i])) {
      ctx.fail(where + ": accessor " + std::to_string(index) + " (" + semantic + ") element " +
               std::to_string(i / n) + " is NaN or infinite");
    }
  }
  return out;
}

PrimitiveMesh convertPrimitive(LoadContext& ctx, const tinygltf::Primitive& prim, int mesh_index,
                               int p, const std::string& where) {
  PrimitiveMesh pm;
  pm.mesh_index = mesh_index;
  pm.primitive_index = p;
  pm.material = prim.material;
  Mesh& m = pm.mesh;
  const auto attr = [&](const char* name) {
    const auto it = prim.attributes.find(name);
    return it == prim.attributes.end() ? -1 : it->second;
  };
  const int pos = attr("POSITION");
  if (pos < 0) ctx.fail(where + ": no POSITION attribute");
  if (static_cast<std::size_t>(pos) < ctx.model.accessors.size() &&
      ctx.model.accessors[static_cast<std::size_t>(pos)].count > ctx.options.max_vertices) {
    ctx.fail(where + ": accessor " + std::to_string(pos) + " (POSITION) has " +
             std::to_string(ctx.model.accessors[static_cast<std::size_t>(pos)].count) +
             " vertices, over the limit of " + std::to_string(ctx.options.max_vertices));
  }
  m.positions = readVectors<glm::vec3>(ctx, pos, where, "POSITION", TINYGLTF_TYPE_VEC3);
  const std::size_t n = m.positions.size();
  const auto sameCount = [&](std::size_t count, int accessor, const char* name) {
    if (count != n) {
      ctx.fail(where + ": accessor " + std::to_string(accessor) + " (" + name + ") has " +
               std::to_string(count) + " elements, POSITION has " + std::to_string(n));
    }
  };
  if (const int a = attr("NORMAL"); a >= 0) {
    m.normals = readVectors<glm::vec3>(ctx, a, where, "NORMAL", TINYGLTF_TYPE_VEC3);
    sameCount(m.normals.size(), a, "NORMAL");
    pm.had_normals = true;
  }
  if (const int a = attr("TANGENT"); a >= 0) {
    m.tangents = readVectors<glm::vec4>(ctx, a, where, "TANGENT", TINYGLTF_TYPE_VEC4);
    sameCount(m.tangents.size(), a, "TANGENT");
  }
  if (const int a = attr("TEXCOORD_0"); a >= 0) {
    m.uv0 = readVectors<glm::vec2>(ctx, a, where, "TEXCOORD_0", TINYGLTF_TYPE_VEC2);
    sameCount(m.uv0.size(), a, "TEXCOORD_0");
    pm.uv_accessor[0] = a;
  }
  if (const int a = attr("TEXCOORD_1"); a >= 0) {
    m.uv1 = readVectors<glm::vec2>(ctx, a, where, "TEXCOORD_1", TINYGLTF_TYPE_VEC2);
    sameCount(m.uv1.size(), a, "TEXCOORD_1");
    pm.uv_accessor[1] = a;
  }
  if (prim.indices >= 0) {
    m.indices = readAccessor<std::uint32_t>(ctx, prim.indices, where, "indices",
                                            TINYGLTF_TYPE_SCALAR, true);
    if (const auto bad = firstIndexOutOfRange(m)) {
      ctx.fail(where + ": accessor " + std::to_string(prim.indices) + " (indices): index " +
               std::to_string(m.indices[*bad]) + " at position " + std::to_string(*bad) +
               " is past the vertex count " + std::to_string(n));
    }
  } else {
    m.indices.resize(n);
    for (std::size_t i = 0; i < n; ++i) m.indices[i] = static_cast<std::uint32_t>(i);
  }
  if (m.indices.size() % 3 != 0) {
    ctx.fail(where + ": " + std::to_string(m.indices.size()) +
             (prim.indices >= 0 ? " indices" : " vertices (not indexed)") +
             " is not a multiple of 3 for TRIANGLES");
  }
  const std::size_t dropped = removeDegenerateTriangles(m);
  if (dropped > 0 && m.indices.empty()) {
    ctx.fail(where + ": all " + std::to_string(dropped) + " triangles are degenerate (zero area)");
  }
  if (dropped > 0) {
    ctx.warn(where + ": dropped " + std::to_string(dropped) + " degenerate (zero-area) triangles");
  }
  return pm;
}

}  // namespace

std::vector<PrimitiveMesh> convertMesh(LoadContext& ctx, int mesh_index) {
  const tinygltf::Mesh& gm = ctx.model.meshes[static_cast<std::size_t>(mesh_index)];
  std::vector<PrimitiveMesh> out;
  for (std::size_t p = 0; p < gm.primitives.size(); ++p) {
    const tinygltf::Primitive& prim = gm.primitives[p];
    const std::string where =
        "mesh " + std::to_string(mesh_index) + " primitive " + std::to_string(p);
    if (prim.mode != TINYGLTF_MODE_TRIANGLES) {
      static const char* kModes[] = {"POINTS",    "LINES",          "LINE_LOOP",   "LINE_STRIP",
                                     "TRIANGLES", "TRIANGLE_STRIP", "TRIANGLE_FAN"};
      const std::string mode = prim.mode >= 0 && prim.mode <= 6
                                   ? kModes[prim.mode]
                                   : "mode " + std::to_string(prim.mode);
      ctx.warn(where + ": skipped: " + mode + " primitives are not supported, only TRIANGLES");
      continue;
    }
    out.push_back(convertPrimitive(ctx, prim, mesh_index, static_cast<int>(p), where));
    out.back().mesh.name = gm.name;
    if (gm.primitives.size() > 1) out.back().mesh.name += "/" + std::to_string(p);
  }
  return out;
}

}  // namespace skin::gltf
