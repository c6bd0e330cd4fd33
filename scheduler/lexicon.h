#pragma once
// Phase durations per behaviour type and lexeme, kept as data (`anima lexicon` lists them).
// A behaviour's phases lie between consecutive default sync points (markup/behavior_types.h):
// gesture/pointing/head: preparation, pre-stroke hold, stroke (in, out), post-stroke hold,
// retraction (McNeill 1992); gaze/posture: preparation, hold, retraction; face: attack,
// sustain, decay; the rest: one phase start -> end.

#include <optional>
#include <span>
#include <string_view>

#include "markup/behavior_types.h"

namespace anima::scheduler {

enum class PhaseKind : uint8_t {
  Motion,  // keeps its default length when it can
  Hold,    // stretches first so that strokes land on their markers
};

struct PhaseSpec {
  double min_s = 0.0;
  double default_s = 0.0;
  double max_s = 1e9;  // effectively unbounded
  PhaseKind kind = PhaseKind::Motion;
};

inline constexpr int kMaxPhases = 6;

struct LexiconEntry {
  markup::BehaviorType type;
  std::string_view lexeme;  // upper case; empty = the type's default entry
  PhaseSpec phases[kMaxPhases];
  int phase_count = 0;
  double cycle_s = 0.0;     // head: one repetition (stroke -> stroke:1)
  std::string_view description;
};

// The entry for a type and lexeme. For types whose lexeme is open (gaze, speech, ...) the
// lexeme is ignored. nullopt when the type needs a lexeme the lexicon does not know.
const LexiconEntry* findLexiconEntry(markup::BehaviorType type, std::string_view lexeme);

// Whether a type carries a lexeme that must be in the lexicon.
bool typeNeedsLexeme(markup::BehaviorType type);

// Every entry, for listing.
std::span<const LexiconEntry> lexiconEntries();

// Speech stretch limits: between two sync points speech may run 0.5x to 3x its natural length.
inline constexpr double kSpeechMinStretch = 0.5;
inline constexpr double kSpeechMaxStretch = 3.0;

}  // namespace anima::scheduler
