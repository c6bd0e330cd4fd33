// Placeholder until the Vhml reader lands (issue 3): reports that the language is not read yet.
#include "markup/detail/readers.h"

namespace anima::markup::detail {

void readVhml(const XmlSource& source, const ReadOptions& options, Document&, Diagnostics& out) {
  out.error(BmlWarning::PARSING_FAILURE, options.file, source.pos(source.root()),
            "Vhml documents are not read yet");
}

}  // namespace anima::markup::detail

#include "markup/vocabulary.h"
namespace anima::markup::detail {
void appendVhmlVocabulary(std::vector<VocabularyEntry>&) {}
}  // namespace anima::markup::detail
