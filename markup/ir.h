#pragma once
// The intermediate form every reader (BML, FML, VHML, MPML) produces and the scheduler consumes.
// Plain data: strings and vectors, built once per document. The scheduler compiles it into an
// immutable flat plan (scheduler/plan.h). No XML type appears here.

#include <cmath>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "markup/behavior_types.h"
#include "markup/diagnostics.h"
#include "markup/names.h"

namespace anima::markup {

enum class Language : uint8_t { Unknown, Bml, Fml, Vhml, Mpml, Mpml3d };
std::string_view languageName(Language language);

enum class Composition : uint8_t { Merge, Append, Replace };

// The BML dialect a block was written in (EXPECTATIONS.md §2).
enum class BmlDialect : uint8_t {
  Bml10,       // the 1.0 namespace
  Draft1,      // no namespace, <text><sync> speech
  Vienna,      // no namespace, <tm> markers or raw speech text (2006 draft, GALA 2006 lecture)
  Mindmakers,  // Greta / SEMAINE
  SmartBody,   // <act><bml> wrapper
};
std::string_view compositionName(Composition composition);  // "MERGE", "APPEND", "REPLACE"

// A point in time named by markup: `[block:]behaviour:sync[:iteration] [+|- offset]`, or a bare
// offset from the block start (behavior empty). Times are seconds.
struct SyncRef {
  std::string block;     // empty: the block the reference appears in
  std::string behavior;  // empty: the block start ("bml:start"); offset_s is then block-relative
  std::string sync;      // "start", "stroke", "tm1", ...; empty when behavior is empty
  int iteration = 0;     // stroke:n; 0 = none
  double offset_s = 0.0;
  SourcePos pos;         // the attribute or <sync ref> that holds it

  bool isBlockStart() const { return behavior.empty(); }
  // Sync key as it appears in schedule JSON: "stroke", "stroke:2", "tm1".
  std::string syncKey() const { return iteration > 0 ? sync + ":" + std::to_string(iteration) : sync; }
};

// `start="s1:tm1+2"` on behaviour g1: g1:start == s1:tm1 + 2.
struct SyncBinding {
  std::string sync;  // own sync key: "start", "stroke:1", ...
  SyncRef ref;
  SourcePos pos;     // the attribute
};

// A named parameter of a behaviour, as BML 1.0 spells it (amount, influence, target, mode,
// offsetAngle, offsetDirection, repetition, au, side, manner, stance, ...).
struct Param {
  std::string name;
  std::string text;      // canonical text (enums upper case)
  double number = 0.0;   // valid when numeric
  bool numeric = false;
};

// A marker inside speech text: `<sync id>`, `<tm id>`, `<mark name>`.
struct SpeechMarker {
  std::string id;
  uint32_t word_index = 0;  // number of words of the text before the marker
  double time_s = std::numeric_limits<double>::quiet_NaN();  // explicit time after speech start, NaN = none
  SourcePos pos;
};

// Prosody or text interpretation over a word range of a speech (VHML SML: rate, pitch, volume,
// emph, say-as, voice, phoneme; SSML in a BML description: prosody, break, emphasis, say-as,
// phoneme), for the speech timing model and the TTS. Words are counted as for
// SpeechMarker::word_index. A "break" covers no words (first_word == end_word): a pause of
// `value` seconds ("0.5") before word first_word, or after the last word when that is the count.
struct ProsodySpan {
  uint32_t first_word = 0;
  uint32_t end_word = 0;  // one past the last word
  std::string kind;       // "rate", "pitch", "range", "volume", "emphasis", "say-as", "voice", "phoneme", "emotion"
  std::string value;      // as written: "-20%", "+10%", "loud", "strong", "date"
  // Multiplier for rate/pitch/range/volume (1 = unchanged) when the value is a signed
  // percentage or a named level; 1 otherwise. A rate of 0.8 makes the words last 1/0.8 as long.
  double scale = 1.0;
};

struct Behavior {
  std::string id;
  BehaviorType type = BehaviorType::Wait;
  std::string lexeme;     // upper case; empty when the type has none
  std::string character;  // empty: the block's character
  SourcePos pos;          // the element's `<`
  bool required = false;  // inside <required>
  std::vector<SyncBinding> syncs;
  std::vector<Param> params;
  // speech
  std::string text;       // whitespace-normalised
  std::vector<SpeechMarker> markers;
  std::string audio_ref;  // pre-1.0 `ref="x.wav"`
  std::string audio_path; // audio_ref resolved against the document's folder, when that file exists
  std::vector<ProsodySpan> prosody;  // VHML SML / SSML spans over the words of `text`

  const Param* param(std::string_view name) const {
    for (const auto& p : params)
      if (sameName(p.name, name)) return &p;
    return nullptr;
  }
  double number(std::string_view name, double fallback) const {
    const Param* p = param(name);
    return p && p->numeric ? p->number : fallback;
  }
};

enum class ConstraintKind : uint8_t { Synchronize, Before, After };

// <synchronize ref?>: every term (and ref) equal. <before ref>: every term <= ref.
// <after ref>: every term >= ref. A term is time(point) + offset.
struct Constraint {
  ConstraintKind kind = ConstraintKind::Synchronize;
  std::string id;  // the enclosing <constraint id>, may be empty
  bool has_ref = false;
  SyncRef ref;
  std::vector<SyncRef> terms;
  bool required = false;
  SourcePos pos;
};

struct Block {
  std::string id;
  bool id_generated = false;
  std::string character;
  Composition composition = Composition::Merge;
  SourcePos pos;
  std::vector<Behavior> behaviors;
  std::vector<Constraint> constraints;
  double submitted_s = 0.0;  // realizer clock time of submission (FILE@T)
  // Seconds after the document's submission at which this block is submitted: an MPML3D Task
  // started by an external event at T has T - document submission. The scheduler submits the
  // block at submitted_s + submit_delay_s. 0 for every other block.
  double submit_delay_s = 0.0;
  // MPML3D Task priority (higher pre-empts lower); 0 elsewhere.
  int priority = 0;
  // Composition follows priority against what runs when the block is submitted (an MPML3D Task
  // started by an event): higher than every running block REPLACE, lower than one APPEND,
  // otherwise MERGE. composition is then ignored.
  bool compose_by_priority = false;
  // The dialect the block was written in (every non-BML reader's blocks are Bml10). Feedback
  // reports the dialect's default sync points as well (EXPECTATIONS §2).
  BmlDialect dialect = BmlDialect::Bml10;
};

// Declared event of FML/MPML documents, with its initial value.
struct EventDecl {
  std::string name;
  std::string value;
  SourcePos pos;
};

struct Document {
  std::string file;
  Language language = Language::Unknown;
  std::vector<Block> blocks;
  std::vector<EventDecl> events;
};

}  // namespace anima::markup
