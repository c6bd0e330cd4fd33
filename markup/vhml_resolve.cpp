// Resolution of the VHML reader's anchors into SyncRefs and of its parts into speech
// behaviours (detail/vhml_parts.h).
#include <algorithm>

#include "markup/detail/fml_timebase.h"
#include "markup/detail/vhml_parts.h"

namespace anima::markup::detail {
namespace {

SyncRef resolve(std::vector<Part>& parts, Anchor a) {
  double offset = 0.0;
  for (size_t guard = 0; guard <= parts.size(); ++guard) {
    offset += a.offset_s;
    if (a.part < 0) return blockStartRef(offset);
    Part& p = parts[static_cast<size_t>(a.part)];
    if (p.count > 0) {
      if (!a.mark.empty()) return pointRef(p.id, a.mark, offset);
      if (a.word == 0) return pointRef(p.id, "start", offset);
      if (a.word >= p.count) return pointRef(p.id, "end", offset);
      p.generated.insert(a.word);
      return pointRef(p.id, "w" + std::to_string(a.word), offset);
    }
    a = p.start;
  }
  return blockStartRef(offset);
}

}  // namespace

std::vector<SpeechMarker> buildVhmlBlock(VhmlParts& v, Block& block) {
  std::vector<SpeechMarker> lost;
  auto& parts = v.parts;
  int speech = 0;
  for (auto& p : parts)
    if (p.count > 0) p.id = "s" + std::to_string(++speech);
  std::vector<Behavior> speeches(parts.size());
  for (size_t i = 0; i < parts.size(); ++i) {
    Part& p = parts[i];
    if (p.count == 0) {
      lost.insert(lost.end(), p.marks.begin(), p.marks.end());
      continue;
    }
    Behavior& s = speeches[i];
    s.id = p.id;
    s.type = BehaviorType::Speech;
    s.pos = p.pos;
    s.character = p.character;
    s.text = p.text;
    s.params = p.voice;
    s.prosody = p.prosody;
    bindTo(s, "start", resolve(parts, p.start));
  }
  for (auto& pend : v.pending) {
    Behavior& b = pend.b;
    if (!pend.start_after.empty()) bindTo(b, "start", pointRef(pend.start_after, "end"));
    else bindTo(b, "start", resolve(parts, pend.start));
    if (pend.has_end) bindTo(b, "end", resolve(parts, pend.end));
    else if (pend.duration_s >= 0) bindOwn(b, "end", "start", pend.duration_s);
    if (pend.has_cap) {
      Constraint c;
      c.kind = ConstraintKind::Before;
      c.has_ref = true;
      c.ref = resolve(parts, pend.cap);
      c.terms.push_back(pointRef(b.id, "end"));
      c.pos = b.pos;
      block.constraints.push_back(std::move(c));
    }
  }
  for (const auto& [prev, next] : v.channel_pairs) {
    Constraint c;
    c.kind = ConstraintKind::Before;
    c.has_ref = true;
    c.ref = pointRef(next, "start");
    c.terms.push_back(pointRef(prev, "end"));
    block.constraints.push_back(std::move(c));
  }
  // Markers after every reference is resolved (resolution creates the generated ones).
  for (size_t i = 0; i < parts.size(); ++i) {
    Part& p = parts[i];
    if (p.count == 0) continue;
    std::vector<SpeechMarker> markers = p.marks;
    for (uint32_t w : p.generated) {
      SpeechMarker m;
      m.id = "w" + std::to_string(w);
      m.word_index = w;
      m.pos = p.pos;
      markers.push_back(std::move(m));
    }
    std::stable_sort(markers.begin(), markers.end(),
                     [](const SpeechMarker& a, const SpeechMarker& b) { return a.word_index < b.word_index; });
    speeches[i].markers = std::move(markers);
  }
  for (const Slot& slot : v.slots) {
    if (slot.index < 0) continue;
    if (slot.is_part) block.behaviors.push_back(std::move(speeches[static_cast<size_t>(slot.index)]));
    else block.behaviors.push_back(std::move(v.pending[static_cast<size_t>(slot.index)].b));
  }
  return lost;
}

}  // namespace anima::markup::detail
