#pragma once
// Private: bounds-checked reads of glTF accessors into plain arrays. Every index, offset, stride
// and count is checked against the model before a byte is read, so hostile files give a
// CharacterError (BadAccessor / Unsupported), never an out-of-bounds read.

#include <cstdint>
#include <string>
#include <vector>

#include "character/detail/tinygltf.h"
#include "character/error.h"

namespace anima::character::detail {

// Reads accessor `index` as `components` floats per element (TINYGLTF_TYPE_* must have exactly
// that many components). Integer types are converted, normalised when the accessor says so.
// `what` names the use in messages ("POSITION of mesh 'Head'").
Status readFloats(const tinygltf::Model& model, int index, int components, const std::string& what,
                  std::vector<float>& out, size_t& out_count);

// Reads an integer accessor (UNSIGNED_BYTE/SHORT/INT) with `components` per element.
Status readUints(const tinygltf::Model& model, int index, int components, const std::string& what,
                 std::vector<uint32_t>& out, size_t& out_count);

}  // namespace anima::character::detail
