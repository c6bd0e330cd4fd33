#include "scheduler/lexicon.h"

#include <array>

#include "markup/names.h"

namespace anima::scheduler {
namespace {

using markup::BehaviorType;
constexpr PhaseKind M = PhaseKind::Motion;
constexpr PhaseKind H = PhaseKind::Hold;
constexpr double kInf = 1e9;

constexpr PhaseSpec mo(double min_s, double def_s) { return {min_s, def_s, kInf, M}; }
constexpr PhaseSpec ho(double def_s) { return {0.0, def_s, kInf, H}; }

// Gesture-like: preparation, pre-stroke hold, stroke in, stroke out, post-stroke hold, retraction.
constexpr LexiconEntry gesture(BehaviorType t, std::string_view lex, double prep, double in, double out,
                               double post_hold, double retract, std::string_view what, double cycle = 0.0) {
  return {t, lex, {mo(0.05, prep), ho(0.0), mo(0.02, in), mo(0.02, out), ho(post_hold), mo(0.05, retract)}, 6, cycle, what};
}
// Gaze/posture: preparation, hold, retraction.
constexpr LexiconEntry held3(BehaviorType t, std::string_view lex, double prep, double hold, double retract,
                             std::string_view what) {
  return {t, lex, {mo(0.02, prep), ho(hold), mo(0.02, retract)}, 3, 0.0, what};
}
constexpr LexiconEntry single(BehaviorType t, std::string_view lex, double dur, std::string_view what,
                              PhaseKind kind = M, double min_s = 0.02) {
  return {t, lex, {{min_s, dur, kInf, kind}}, 1, 0.0, what};
}

constexpr auto kEntries = std::to_array<LexiconEntry>({
    // speech durations come from the speech timing model; this entry is for listing only.
    single(BehaviorType::Speech, "", 0.0, "duration from the speech timing model (text or TTS); 0.5x-3x stretch between sync points", H, 0.0),

    gesture(BehaviorType::Gesture, "BEAT", 0.25, 0.12, 0.12, 0.1, 0.35, "baton beat on the stress"),
    gesture(BehaviorType::Gesture, "DEICTIC", 0.45, 0.15, 0.15, 0.4, 0.5, "pointing at a referent"),
    gesture(BehaviorType::Gesture, "POINT", 0.45, 0.15, 0.15, 0.4, 0.5, "pointing at a referent"),
    gesture(BehaviorType::Gesture, "CONDUIT", 0.4, 0.2, 0.2, 0.3, 0.5, "palm-up offering of an idea"),
    gesture(BehaviorType::Gesture, "ICONIC", 0.4, 0.25, 0.25, 0.3, 0.5, "depicts a concrete shape"),
    gesture(BehaviorType::Gesture, "METAPHORIC", 0.4, 0.25, 0.25, 0.3, 0.5, "depicts an abstract idea"),
    gesture(BehaviorType::Gesture, "CONTRAST", 0.4, 0.2, 0.2, 0.3, 0.5, "one hand then the other"),
    gesture(BehaviorType::Gesture, "WAVE", 0.4, 0.3, 0.3, 0.2, 0.5, "greeting wave"),
    gesture(BehaviorType::Gesture, "SHRUG", 0.3, 0.2, 0.2, 0.3, 0.4, "shoulders up, palms open"),
    gesture(BehaviorType::Gesture, "OPEN", 0.4, 0.2, 0.2, 0.3, 0.5, "both hands open outward"),
    gesture(BehaviorType::Gesture, "CYCLE", 0.4, 0.3, 0.3, 0.2, 0.5, "circular rolling motion"),
    gesture(BehaviorType::Gesture, "STOP", 0.3, 0.15, 0.15, 0.4, 0.4, "palm out, halting"),
    gesture(BehaviorType::Gesture, "HELLO", 0.4, 0.3, 0.3, 0.2, 0.5, "greeting: raised open hand"),
    gesture(BehaviorType::Gesture, "SIGH", 0.3, 0.4, 0.4, 0.2, 0.4, "shoulders rise and fall with the breath"),
    gesture(BehaviorType::Gesture, "BEAT_SINGLE", 0.25, 0.12, 0.12, 0.1, 0.35, "one baton beat (MPML)"),

    gesture(BehaviorType::Pointing, "", 0.45, 0.15, 0.15, 0.5, 0.5, "index finger at the target"),

    gesture(BehaviorType::Head, "NOD", 0.1, 0.15, 0.15, 0.0, 0.2, "pitch down and back, per repetition", 0.35),
    gesture(BehaviorType::Head, "SHAKE", 0.1, 0.2, 0.2, 0.0, 0.2, "yaw left-right, per repetition", 0.45),
    gesture(BehaviorType::Head, "TILT", 0.15, 0.2, 0.2, 0.2, 0.25, "roll toward a shoulder", 0.5),
    gesture(BehaviorType::Head, "TILT_LEFT", 0.15, 0.2, 0.2, 0.2, 0.25, "roll toward the left shoulder", 0.5),
    gesture(BehaviorType::Head, "TILT_RIGHT", 0.15, 0.2, 0.2, 0.2, 0.25, "roll toward the right shoulder", 0.5),
    gesture(BehaviorType::Head, "TURN_LEFT", 0.15, 0.2, 0.2, 0.3, 0.25, "yaw to the left and back", 0.5),
    gesture(BehaviorType::Head, "TURN_RIGHT", 0.15, 0.2, 0.2, 0.3, 0.25, "yaw to the right and back", 0.5),
    gesture(BehaviorType::Head, "TURN_UP", 0.15, 0.2, 0.2, 0.3, 0.25, "pitch up and back", 0.5),
    gesture(BehaviorType::Head, "TURN_DOWN", 0.15, 0.2, 0.2, 0.3, 0.25, "pitch down and back", 0.5),
    gesture(BehaviorType::Head, "TOSS", 0.1, 0.15, 0.2, 0.0, 0.25, "quick upward toss (SmartBody)", 0.4),
    gesture(BehaviorType::Head, "WIGGLE", 0.1, 0.15, 0.15, 0.0, 0.2, "small fast roll oscillation (SmartBody)", 0.3),
    gesture(BehaviorType::Head, "WAGGLE", 0.1, 0.2, 0.2, 0.0, 0.2, "side-to-side waggle (SmartBody)", 0.4),
    gesture(BehaviorType::Head, "ORIENT", 0.2, 0.2, 0.2, 0.3, 0.3, "orient toward a direction (SmartBody)", 0.5),

    single(BehaviorType::HeadDirectionShift, "", 0.5, "turn the rest head direction toward the target"),
    held3(BehaviorType::Gaze, "", 0.25, 1.5, 0.3, "look at the target, hold, return to the rest gaze"),
    single(BehaviorType::GazeShift, "", 0.4, "change the rest gaze to the target"),
    held3(BehaviorType::Posture, "", 1.0, 2.0, 1.0, "take the posture, hold, return"),
    single(BehaviorType::PostureShift, "", 1.0, "change the rest posture"),
    single(BehaviorType::Locomotion, "", 2.0, "walk to the target (duration grows with distance)"),
    single(BehaviorType::Wait, "", 0.0, "does nothing; lasts its duration or as constrained", H, 0.0),
    single(BehaviorType::FaceShift, "", 0.4, "change the rest expression"),
    held3(BehaviorType::FaceLexeme, "", 0.3, 1.0, 0.3, "attack, sustain, decay"),
    held3(BehaviorType::FaceFacs, "", 0.3, 1.0, 0.3, "attack, sustain, decay of one action unit"),
    held3(BehaviorType::Face, "", 0.3, 1.0, 0.3, "attack, sustain, decay"),
});

}  // namespace

bool typeNeedsLexeme(markup::BehaviorType type) {
  return type == BehaviorType::Gesture || type == BehaviorType::Head;
}

namespace {
// Per type, its run of entries in kEntries (entries of a type are listed together): a lookup
// scans only its type's entries, and a type whose lexeme is open none (its entry is the last
// of its run without a lexeme, found here once).
struct TypeRange {
  uint16_t first = 0, end = 0;
  int16_t open_entry = -1;  // index in kEntries; -1 when there is none
};
constexpr std::array<TypeRange, markup::kBehaviorTypeCount> kTypeRanges = [] {
  std::array<TypeRange, markup::kBehaviorTypeCount> r{};
  // Set here as well: g++ 12 leaves r{} zero-filled in this constant-evaluated lambda despite
  // the default member initializer, and every open type then finds the first entry (the
  // lexicon test catches it).
  for (TypeRange& t : r) t.open_entry = -1;
  for (size_t i = kEntries.size(); i-- > 0;) {
    TypeRange& t = r[static_cast<size_t>(kEntries[i].type)];
    if (t.end == 0) t.end = static_cast<uint16_t>(i + 1);
    t.first = static_cast<uint16_t>(i);
    if (t.open_entry < 0 && kEntries[i].lexeme.empty()) t.open_entry = static_cast<int16_t>(i);
  }
  return r;
}();
static_assert([] {
  for (size_t i = 0; i < kEntries.size(); ++i) {
    const TypeRange& t = kTypeRanges[static_cast<size_t>(kEntries[i].type)];
    if (i < t.first || i >= t.end) return false;
  }
  for (const TypeRange& t : kTypeRanges)
    for (size_t i = t.first; i < t.end; ++i)
      if (kEntries[i].type != kEntries[t.first].type) return false;
  return true;
}(), "the entries of a type must be listed together");
}  // namespace

const LexiconEntry* findLexiconEntry(markup::BehaviorType type, std::string_view lexeme) {
  const TypeRange& range = kTypeRanges[static_cast<size_t>(type)];
  if (!typeNeedsLexeme(type)) return range.open_entry < 0 ? nullptr : &kEntries[static_cast<size_t>(range.open_entry)];
  for (size_t i = range.first; i < range.end; ++i)
    if (markup::sameName(kEntries[i].lexeme, lexeme)) return &kEntries[i];
  return nullptr;
}

std::span<const LexiconEntry> lexiconEntries() { return kEntries; }

}  // namespace anima::scheduler
