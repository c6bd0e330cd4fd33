#include "markup/vocabulary.h"

namespace anima::markup {

std::vector<VocabularyEntry> readerVocabulary() {
  std::vector<VocabularyEntry> out;
  detail::appendBmlVocabulary(out);
  detail::appendFmlVocabulary(out);
  detail::appendVhmlVocabulary(out);
  detail::appendMpmlVocabulary(out);
  return out;
}

}  // namespace anima::markup
