#pragma once
// The reader's floor, for docs/BENCHMARKS.md: pugixml's parse of a BML block plus the least a
// reader must do after it: walk the elements and attributes once into flat arrays of views
// (behaviour ids and types, sync bindings split into behaviour, sync and offset, parameters,
// speech text and markers with word indices). No diagnostics, positions, dialects, validation
// or references resolved: what it costs bounds from below what read + IR can cost.

#include <pugixml.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace anima::bench {

struct FlatBlock {
  struct Ref {
    std::string_view behavior, sync;
    double offset_s = 0.0;
  };
  struct Binding {
    std::string_view own;
    Ref ref;
  };
  struct Param {
    std::string_view name, value;
  };
  struct Behavior {
    std::string_view id, type;
    uint32_t first_binding = 0, bindings = 0, first_param = 0, params = 0;
  };
  struct Marker {
    std::string_view id;
    uint32_t word_index = 0;
  };
  std::vector<Behavior> behaviors;
  std::vector<Binding> bindings;
  std::vector<Param> params;
  std::vector<Marker> markers;
  std::string text;
};

// Fills out from the children of the document's root element; returns how many it read.
size_t walkBlock(const pugi::xml_document& doc, FlatBlock& out);

}  // namespace anima::bench
