#pragma once
// Helpers for the BML reader tests: read a string or a conformance file, find behaviours,
// bindings and diagnostics.

#include <doctest/doctest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

#include "markup/reader.h"

namespace anima::markup::test {

struct ReadResult {
  Document doc;
  Diagnostics diags;

  const Block* block(size_t i = 0) const { return i < doc.blocks.size() ? &doc.blocks[i] : nullptr; }
  const Behavior* beh(std::string_view id) const {
    for (const Block& b : doc.blocks)
      for (const Behavior& x : b.behaviors)
        if (x.id == id) return &x;
    return nullptr;
  }
  size_t count(std::string_view code) const {
    size_t n = 0;
    for (const Diagnostic& d : diags.items()) n += d.code == code;
    return n;
  }
  const Diagnostic* first(std::string_view code) const {
    for (const Diagnostic& d : diags.items())
      if (d.code == code) return &d;
    return nullptr;
  }
  // Diagnostics that would reach a BML client as warningFeedback.
  size_t feedbackCount() const {
    size_t n = 0;
    for (const Diagnostic& d : diags.items()) n += d.bml_type != BmlWarning::None;
    return n;
  }
  std::string dump() const {
    std::string out;
    for (const Diagnostic& d : diags.items()) out += formatDiagnostic(d) + "\n";
    return out;
  }
};

inline const SyncBinding* binding(const Behavior* beh, std::string_view sync) {
  if (!beh) return nullptr;
  for (const SyncBinding& b : beh->syncs)
    if (b.sync == sync) return &b;
  return nullptr;
}

inline std::string conformancePath(std::string_view rel) {
  return std::string(ANIMA_TEST_DATA) + "/conformance/bml/" + std::string(rel);
}

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline ReadResult readString(std::string_view xml, std::string file = "inline.bml") {
  ReadResult r;
  ReadOptions options;
  options.file = std::move(file);
  r.doc = readDocument(xml, options, r.diags);
  return r;
}

// Reads tests/data/conformance/bml/<rel>; diagnostics name the file by its base name.
inline ReadResult readConformance(std::string_view rel) {
  std::string path = conformancePath(rel);
  std::string bytes = slurp(path);
  REQUIRE_MESSAGE(!bytes.empty(), "cannot read " << path);
  ReadResult r;
  ReadOptions options;
  options.file = std::string(rel.substr(rel.rfind('/') + 1));
  options.base_dir = path.substr(0, path.rfind('/'));
  r.doc = readDocument(bytes, options, r.diags);
  return r;
}

}  // namespace anima::markup::test
