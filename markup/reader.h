#pragma once
// Reading markup: bytes in, IR (markup/ir.h) and diagnostics out. The language comes from the
// root element, never from the file name (DESIGN.md). Never throws; bad input is diagnosed.

#include <string>
#include <string_view>
#include <vector>

#include "markup/diagnostics.h"
#include "markup/ir.h"

namespace anima::markup {

// An event set from outside (`--event NAME=VALUE@T`): FML excl/repeat and MPML tasks read it.
struct ExternalEvent {
  std::string name;
  std::string value;
  double time_s = 0.0;  // realizer clock; 0 = set before the run starts
};

struct ReadOptions {
  std::string file;       // name used in diagnostics ("-" for stdin)
  std::string base_dir;   // directory relative references (audio files) resolve against
  double submitted_s = 0.0;
  std::vector<ExternalEvent> events;
  // Prefix for generated block ids; a counter keeps them unique across documents of one run.
  int document_index = 0;
};

// Reads one document. Blocks that cannot be read are absent from the result and diagnosed.
Document readDocument(std::string_view bytes, const ReadOptions& options, Diagnostics& out);

// Detects the language of a document from its root element without building the IR.
Language detectLanguage(std::string_view bytes);

}  // namespace anima::markup
