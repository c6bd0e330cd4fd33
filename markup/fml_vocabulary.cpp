// What the iFACE FML reader understands (fml_reader.cpp), for `anima lexicon`.
#include "markup/vocabulary.h"

#include "markup/detail/fml_faps.h"

namespace anima::markup::detail {

void appendFmlVocabulary(std::vector<VocabularyEntry>& out) {
  static const VocabularyEntry kEntries[] = {
      {"fml", "element", "fml", "document", "one MERGE block; children model, story, act/action"},
      {"fml", "element", "model", "declarations", "event and template declarations; no behaviour"},
      {"fml", "element", "event", "event declaration", "name (legacy id), value (legacy val); initial value \"\" by default"},
      {"fml", "element", "template", "template", "name; content expanded where <behavior template> names it"},
      {"fml", "element", "param", "declaration", "accepted and ignored"},
      {"fml", "element", "story", "sequential container", "children one after another"},
      {"fml", "element", "act", "sequential container", "also directly under fml"},
      {"fml", "element", "action", "sequential container", "legacy synonym of act"},
      {"fml", "element", "seq", "sequential container", "child time base = end of the previous child"},
      {"fml", "element", "par", "parallel container", "child time base = container start; ends with the latest child"},
      {"fml", "element", "excl", "choice container", "plays the first child whose event_value (a|b alternatives) equals event_name's value"},
      {"fml", "element", "behavior", "template instance", "template=NAME; expanded in place"},
      {"fml", "element", "talk", "speech", "text content; duration from the speech timing model"},
      {"fml", "element", "expr", "faceLexeme", "type -> lexeme (upper case), value -> amount = value/100, signed, clamped to -100..100"},
      {"fml", "element", "hdmv", "headDirectionShift", "type yaw|pitch|roll (legacy 0|1|2, dir=) -> axis; value degrees -> angle, absolute, held"},
      {"fml", "element", "fap", "face", "type = MPEG-4 FAP 1..68 or name -> fap; value in FAPU"},
      {"fml", "attribute", "begin", "time", "milliseconds from the time base; default 0"},
      {"fml", "attribute", "end", "time", "milliseconds from the time base; default: natural duration"},
      {"fml", "attribute", "value", "amount/angle", "legacy spelling val"},
      {"fml", "attribute", "event_name", "event", "legacy spelling ev_name"},
      {"fml", "attribute", "event_value", "guard", "legacy spelling ev_val; alternatives separated by |"},
      {"fml", "attribute", "repeat", "loop", "N (1..1000) or EVENT;VALUE (until EVENT == VALUE, at least once, bounded)"},
      {"fml", "dialect", "--event NAME=VALUE@T", "event value", "value set at clock time T; excl/repeat read it at the estimated time of the choice"},
  };
  out.insert(out.end(), std::begin(kEntries), std::end(kEntries));
  for (std::string_view fap : kFapNames)
    out.push_back({"fml", "value", fap, "face (MPEG-4 FAP)", "fap type= by name; the number is its place in ISO/IEC 14496-2"});
}

}  // namespace anima::markup::detail
