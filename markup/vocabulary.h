#pragma once
// What each reader understands, for `anima lexicon`: every element, attribute and MPML3D
// method, with what it becomes in the IR. Kept as data next to each reader.

#include <string_view>
#include <vector>

namespace anima::markup {

struct VocabularyEntry {
  std::string_view language;  // "bml", "fml", "vhml", "mpml", "mpml3d"
  std::string_view kind;      // "element", "attribute", "method", "dialect"
  std::string_view name;      // as written in markup, e.g. "gazeShift", "hdmv", "turnHead"
  std::string_view maps_to;   // IR behaviour type or role, e.g. "headDirectionShift", "container"
  std::string_view notes;     // defaults, accepted values, one line
};

// All readers' entries, BML first.
std::vector<VocabularyEntry> readerVocabulary();

namespace detail {
// Each reader contributes its own table (defined in its .cpp file).
void appendBmlVocabulary(std::vector<VocabularyEntry>& out);
void appendFmlVocabulary(std::vector<VocabularyEntry>& out);
void appendVhmlVocabulary(std::vector<VocabularyEntry>& out);
void appendMpmlVocabulary(std::vector<VocabularyEntry>& out);
}  // namespace detail

}  // namespace anima::markup
