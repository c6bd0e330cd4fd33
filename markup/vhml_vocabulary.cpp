// What the VHML reader understands (vhml_reader.cpp), for `anima lexicon`. The action,
// emotion and prosody rows come from the reader's own tables (detail/vhml_tables.h).
#include "markup/detail/vhml_tables.h"
#include "markup/vocabulary.h"

namespace anima::markup::detail {

void appendVhmlVocabulary(std::vector<VocabularyEntry>& out) {
  static const VocabularyEntry kEntries[] = {
      {"vhml", "element", "vhml", "document", "one MERGE block; all character data is speech"},
      {"vhml", "element", "person", "speech", "one speech per part; name -> character; gender, age, category, variant, xml:lang -> voice; disposition -> default emotion (faceLexeme, amount 0.5)"},
      {"vhml", "element", "paragraph", "text group", "no pause, no behaviour (also p)"},
      {"vhml", "element", "p", "text group", "no pause, no behaviour"},
      {"vhml", "element", "mark", "speech marker", "name -> sync point of the speech at that word"},
      {"vhml", "element", "default-emotion", "faceLexeme", "the person's disposition over its text"},
      {"vhml", "element", "emph", "speech prosody", "level none|reduced|moderate|strong, affect; no behaviour"},
      {"vhml", "element", "emphasis", "speech prosody or gesture", "with text: SML emphasis; empty: gesture BEAT"},
      {"vhml", "element", "pause", "speech gap", "length none 0|short 0.25|medium 0.5|long 1.0 s, or time/duration"},
      {"vhml", "element", "break", "speech gap", "size/strength as pause; or time"},
      {"vhml", "element", "jaw-close", "end of OPEN_MOUTH", "ends the running jaw-open there"},
      {"vhml", "element", "embed", "unsupported", "warning, no time"},
      {"vhml", "element", "audio", "unsupported", "warning; its text is spoken"},
      {"vhml", "element", "dmml", "wrapper", "AIML rules are not interpreted; template content is read as VHML (also aiml, category)"},
      {"vhml", "element", "template", "DMML template", "content read as VHML"},
      {"vhml", "attribute", "intensity", "amount", "0..100 (or N%) -> amount = intensity/100; default 0.5; clamped"},
      {"vhml", "attribute", "duration", "end", "end = start + duration; ms/s suffix, bare = ms"},
      {"vhml", "attribute", "wait", "speech hold", "the speech goes on at element start + wait"},
      {"vhml", "attribute", "mark", "speech marker", "names the marker where the element starts"},
      {"vhml", "attribute", "repeat", "repetition", "head: repetition=N; others: N behaviours back to back"},
      {"vhml", "attribute", "which", "side", "left|right|both for eyebrows, wink, blink"},
  };
  out.insert(out.end(), std::begin(kEntries), std::end(kEntries));
  for (std::string_view e : kVhmlEmotions)
    out.push_back({"vhml", "element", e, e == "neutral" ? "no emotion" : "faceLexeme",
                   "EML span; lexeme = the element name in upper case"});
  for (const auto& a : kVhmlActions)
    out.push_back({"vhml", "element", a.element, behaviorTypeName(a.type),
                   !a.lexeme.empty() ? a.lexeme : !a.direction.empty() ? a.direction : "AU (faceFacs)"});
  for (const auto& p : kSmlProsody)
    out.push_back({"vhml", "element", p.element, "speech prosody", p.kind});
}

}  // namespace anima::markup::detail
