// What the MPML readers understand (mpml_reader.cpp, mpml_classic.cpp), for `anima lexicon`.
// The MPML3D methods come from the call table itself (detail/mpml_call.h).
#include "markup/detail/mpml_call.h"
#include "markup/vocabulary.h"

namespace anima::markup::detail {

void appendMpmlVocabulary(std::vector<VocabularyEntry>& out) {
  static const VocabularyEntry kEntries[] = {
      {"mpml3d", "element", "MPML3D", "document", "root (also mpml3d); Head and Body"},
      {"mpml3d", "element", "Head", "declarations", "holds Entities"},
      {"mpml3d", "element", "Entities", "declarations", "holds Entity"},
      {"mpml3d", "element", "Entity", "character", "name = agent (behaviour character); type, resourcePath ignored"},
      {"mpml3d", "element", "Property", "hint", "name=voice -> speech voice; others ignored"},
      {"mpml3d", "element", "Body", "tasks", "startImmediately = task names (space or comma separated) started at the document's time"},
      {"mpml3d", "element", "Task", "block", "name, priority; started by startImmediately or --event NAME=any@T; higher priority pre-empts (REPLACE), lower waits (APPEND)"},
      {"mpml3d", "element", "Sequential", "sequential container", "also seq"},
      {"mpml3d", "element", "Parallel", "parallel container", "also par"},
      {"mpml3d", "element", "Action", "call", "entity.method(args); numbers, \"strings\" (\\\" \\\\ escapes), identifiers; typographic quotes read as \" with a warning"},
      {"mpml", "element", "mpml", "document", "one MERGE block (MPML 1.0-3.0, MPML-FLASH)"},
      {"mpml", "element", "head", "declarations", "title, meta, layout, root-layout, region, spot, agent: no behaviour"},
      {"mpml", "element", "body", "sequential container", ""},
      {"mpml", "element", "scene", "sequential container", ""},
      {"mpml", "element", "page", "sequential container", "ref (web page) ignored"},
      {"mpml", "element", "seq", "sequential container", ""},
      {"mpml", "element", "par", "parallel container", ""},
      {"mpml", "element", "agent", "character", "in head: declaration; in body (1.0): its children play as agent id"},
      {"mpml", "element", "speak", "speech", "text; agent= or enclosing agent"},
      {"mpml", "element", "act", "gesture", "act=NAME -> lexeme upper case (2.x/3.0)"},
      {"mpml", "element", "play", "gesture", "act=NAME -> lexeme upper case (1.0)"},
      {"mpml", "element", "move", "locomotion", "spot=S -> target; or x=, y="},
      {"mpml", "element", "emotion", "faceShift", "type -> lexeme, intensity 0..5 -> amount = intensity/5; takes no time in a seq"},
      {"mpml", "element", "pause", "delay", "time/duration seconds (s/ms suffix)"},
      {"mpml", "element", "wait", "delay", "time: a delay; target=V (page variable): warning, skipped"},
      {"mpml", "element", "think", "unsupported", "thought balloon: warning, no time"},
      {"mpml", "element", "txt", "unsupported", "page variable in speech: warning, inserts nothing"},
      {"mpml", "element", "consult", "unsupported", "branch on a page variable: warning, no test played (also switch)"},
      {"mpml", "element", "test", "unsupported", "a case of consult"},
      {"mpml", "element", "execute", "unsupported", "page script: warning, no time"},
      {"mpml", "element", "ref", "unsupported", "external media: warning, no time"},
      {"mpml", "element", "listen", "unsupported", "speech input: warning, no time"},
  };
  out.insert(out.end(), std::begin(kEntries), std::end(kEntries));
  for (const auto& m : mpml3dMethods())
    out.push_back({"mpml3d", "method", m.method, m.supported ? behaviorTypeName(m.type) : "unsupported", m.notes});
}

}  // namespace anima::markup::detail
