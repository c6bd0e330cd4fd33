#pragma once
// Private to markup/: one reader per language, each filling a Document from a loaded source.
// Readers take Diagnostics& and keep going past recoverable errors (drop the behaviour, keep
// the block). Each lives in its own .cpp (bml_reader.cpp, fml_reader.cpp, ...).

#include "markup/detail/xml_source.h"
#include "markup/ir.h"
#include "markup/reader.h"

namespace anima::markup::detail {

void readBml(const XmlSource& source, const ReadOptions& options, Document& out_doc, Diagnostics& out);
void readFml(const XmlSource& source, const ReadOptions& options, Document& out_doc, Diagnostics& out);
void readVhml(const XmlSource& source, const ReadOptions& options, Document& out_doc, Diagnostics& out);
void readMpml(const XmlSource& source, const ReadOptions& options, Document& out_doc, Diagnostics& out);

// Language of a loaded document, from its root element and namespace.
Language languageOf(pugi::xml_node root);

}  // namespace anima::markup::detail
