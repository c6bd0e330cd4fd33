#include "markup/reader.h"

#include "markup/detail/readers.h"

namespace anima::markup {
namespace detail {

Language languageOf(pugi::xml_node root) {
  std::string_view name = localName(root.name());
  if (name == "bml" || name == "act") return Language::Bml;
  if (name == "fml") return Language::Fml;
  if (name == "vhml") return Language::Vhml;
  if (name == "mpml" || name == "MPML") return Language::Mpml;
  if (name == "mpml3d" || name == "MPML3D" || name == "Mpml3d") return Language::Mpml3d;
  return Language::Unknown;
}

}  // namespace detail

Document readDocument(std::string_view bytes, const ReadOptions& options, Diagnostics& out) {
  Document doc;
  doc.file = options.file;
  detail::XmlSource source;
  if (!source.load(bytes, options.file, out)) return doc;
  doc.language = detail::languageOf(source.root());
  switch (doc.language) {
    case Language::Bml: detail::readBml(source, options, doc, out); break;
    case Language::Fml: detail::readFml(source, options, doc, out); break;
    case Language::Vhml: detail::readVhml(source, options, doc, out); break;
    case Language::Mpml:
    case Language::Mpml3d: detail::readMpml(source, options, doc, out); break;
    case Language::Unknown:
      out.error(BmlWarning::PARSING_FAILURE, options.file, source.pos(source.root()),
                std::string("unknown root element <") + source.root().name() +
                    ">: expected bml, fml, vhml, mpml or mpml3d");
      break;
  }
  for (auto& block : doc.blocks) block.submitted_s = options.submitted_s;
  return doc;
}

Language detectLanguage(std::string_view bytes) {
  Diagnostics ignored;
  detail::XmlSource source;
  if (!source.load(bytes, "", ignored)) return Language::Unknown;
  return detail::languageOf(source.root());
}

}  // namespace anima::markup
