// Bounds-checked glTF accessor reads (glTF 2.0 §3.6 buffers, buffer views, accessors).

#include "character/detail/accessor_reader.h"

#include <algorithm>
#include <cstring>

namespace anima::character::detail {
namespace {

int componentCount(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT2: return 4;
    case TINYGLTF_TYPE_MAT3: return 9;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
  }
}

int componentSize(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
  }
}

CharacterError bad(const std::string& what, const std::string& why) {
  return {ErrorCode::BadAccessor, what + ": " + why};
}

// Checks the accessor and returns a pointer to element 0 plus the stride, or an error.
// data == nullptr with ok status means "no bufferView: all zeros".
Status locate(const tinygltf::Model& model, int index, int components, const std::string& what,
              const unsigned char*& data, size_t& stride, size_t& count, int& ctype, bool& normalized) {
  if (index < 0 || static_cast<size_t>(index) >= model.accessors.size()) {
    return bad(what, "accessor index " + std::to_string(index) + " out of range");
  }
  const tinygltf::Accessor& acc = model.accessors[static_cast<size_t>(index)];
  if (acc.sparse.isSparse) {
    return CharacterError{ErrorCode::Unsupported, what + ": sparse accessors are not supported"};
  }
  if (componentCount(acc.type) != components) {
    return bad(what, "accessor " + std::to_string(index) + " has the wrong type");
  }
  const int csize = componentSize(acc.componentType);
  if (csize == 0) return bad(what, "accessor " + std::to_string(index) + " has a bad component type");
  if (acc.count > (size_t{1} << 28)) return bad(what, "accessor count too large");
  ctype = acc.componentType;
  normalized = acc.normalized;
  count = acc.count;
  data = nullptr;
  stride = static_cast<size_t>(csize) * static_cast<size_t>(components);
  if (acc.bufferView < 0) return Ok{};
  if (static_cast<size_t>(acc.bufferView) >= model.bufferViews.size()) {
    return bad(what, "bufferView index " + std::to_string(acc.bufferView) + " out of range");
  }
  const tinygltf::BufferView& view = model.bufferViews[static_cast<size_t>(acc.bufferView)];
  if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= model.buffers.size()) {
    return bad(what, "buffer index " + std::to_string(view.buffer) + " out of range");
  }
  const tinygltf::Buffer& buffer = model.buffers[static_cast<size_t>(view.buffer)];
  const size_t elem = stride;
  if (view.byteStride != 0) {
    if (view.byteStride < elem || view.byteStride > 252) return bad(what, "bad byteStride");
    stride = view.byteStride;
  }
  const uint64_t view_end = static_cast<uint64_t>(view.byteOffset) + view.byteLength;
  if (view_end > buffer.data.size()) return bad(what, "bufferView exceeds its buffer");
  if (count == 0) return Ok{};
  const uint64_t need = static_cast<uint64_t>(acc.byteOffset) + stride * (count - 1) + elem;
  if (need > view.byteLength) return bad(what, "accessor exceeds its bufferView");
  data = buffer.data.data() + view.byteOffset + acc.byteOffset;
  return Ok{};
}

double readComponent(const unsigned char* p, int ctype, bool normalized) {
  switch (ctype) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      int8_t v; std::memcpy(&v, p, 1);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      uint8_t v; std::memcpy(&v, p, 1);
      return normalized ? v / 255.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v; std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v; std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_INT: {
      int32_t v; std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v; std::memcpy(&v, p, 4);
      return v;
    }
    default: {
      float v; std::memcpy(&v, p, 4);
      return v;
    }
  }
}

}  // namespace

Status readFloats(const tinygltf::Model& model, int index, int components, const std::string& what,
                  std::vector<float>& out, size_t& out_count) {
  const unsigned char* data = nullptr;
  size_t stride = 0, count = 0;
  int ctype = 0;
  bool normalized = false;
  Status s = locate(model, index, components, what, data, stride, count, ctype, normalized);
  if (!s) return s;
  const size_t csize = static_cast<size_t>(componentSize(ctype));
  out.assign(count * static_cast<size_t>(components), 0.0f);
  out_count = count;
  if (data == nullptr) return Ok{};
  for (size_t i = 0; i < count; ++i) {
    for (int c = 0; c < components; ++c) {
      const double v = readComponent(data + i * stride + static_cast<size_t>(c) * csize, ctype, normalized);
      out[i * static_cast<size_t>(components) + static_cast<size_t>(c)] = static_cast<float>(v);
    }
  }
  return Ok{};
}

Status readUints(const tinygltf::Model& model, int index, int components, const std::string& what,
                 std::vector<uint32_t>& out, size_t& out_count) {
  const unsigned char* data = nullptr;
  size_t stride = 0, count = 0;
  int ctype = 0;
  bool normalized = false;
  Status s = locate(model, index, components, what, data, stride, count, ctype, normalized);
  if (!s) return s;
  if (ctype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ctype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
      ctype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
    return bad(what, "expected an unsigned integer accessor");
  }
  const size_t csize = static_cast<size_t>(componentSize(ctype));
  out.assign(count * static_cast<size_t>(components), 0u);
  out_count = count;
  if (data == nullptr) return Ok{};
  for (size_t i = 0; i < count; ++i) {
    for (int c = 0; c < components; ++c) {
      const double v = readComponent(data + i * stride + static_cast<size_t>(c) * csize, ctype, false);
      out[i * static_cast<size_t>(components) + static_cast<size_t>(c)] = static_cast<uint32_t>(v);
    }
  }
  return Ok{};
}

}  // namespace anima::character::detail
