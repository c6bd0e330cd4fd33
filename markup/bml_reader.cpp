// Placeholder until the BML reader lands.
#include "markup/detail/readers.h"

namespace anima::markup::detail {

void readBml(const XmlSource& source, const ReadOptions& options, Document&, Diagnostics& out) {
  out.error(BmlWarning::PARSING_FAILURE, options.file, source.pos(source.root()), "BML is not read yet");
}

}  // namespace anima::markup::detail

#include "markup/vocabulary.h"
namespace anima::markup::detail {
void appendBmlVocabulary(std::vector<VocabularyEntry>&) {}
}  // namespace anima::markup::detail
