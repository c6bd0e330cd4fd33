#pragma once
// Private to the BML reader (bml_reader.cpp, bml_behaviors.cpp, bml_speech.cpp,
// bml_constraints.cpp): the state of one document and one block while they are read.

#include <bitset>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "markup/detail/xml.h"
#include "markup/ir.h"
#include "markup/reader.h"

namespace anima::markup::detail {

inline constexpr std::string_view kBmlNamespace = "http://www.bml-initiative.org/bml/bml-1.0";
inline constexpr std::string_view kCoreExtensionsNamespace = "http://www.bml-initiative.org/bml/coreextensions-1.0";
inline constexpr std::string_view kMindmakersNamespace = "http://www.mindmakers.org/projects/BML";
inline constexpr std::string_view kMindmakersXsdNamespace = "org.mindmakers.bml";

// Which flavour of BML a document is written in (bml-1.0.md §12). Decided once per document.
enum class BmlDialect : uint8_t {
  Bml10,       // the 1.0 namespace
  Draft1,      // no namespace, <text><sync> speech
  Vienna,      // no namespace, <tm> markers or raw speech text (2006 draft, GALA 2006 lecture)
  Mindmakers,  // Greta / SEMAINE
  SmartBody,   // <act><bml> wrapper
};

// One kind of dialect rewrite; each is reported once per document (bml_type None).
enum class Rewrite : uint8_t {
  Namespace,             // no namespace / mindmakers namespace / <act> wrapper read as BML 1.0
  TypeToLexeme,          // gesture/head/face type= -> lexeme
  HandToMode,            // hand=LEFT -> mode=LEFT_HAND
  SnakeCaseSync,         // stroke_start, stroke_end, attack_peak -> camelCase
  TmMarkers,             // <tm id time> -> speech markers
  SpeechText,            // text= or raw text in <speech> -> <text>
  Repeats,               // repeats -> repetition
  HeadRotation,          // <head action="ROTATION" rotation=X>
  GesturePoint,          // <gesture type="POINT"> -> <pointing>
  FaceFacs,              // <face type="FACS"> -> <faceFacs>
  FaceLexeme,            // <face type=EYEBROWS/MOUTH ...>, <face><lexeme> -> faceLexeme
  GazeModality,          // gaze type/modality/offsetangle/offsetdirection -> influence/offsetAngle/...
  PostureStance,         // posture stance= attribute -> <stance type>
  Character,             // character= -> characterId
  LowercaseComposition,  // composition="append" / "blend"
  SsmlMark,              // <mark name> / <ssml:mark name="s1:tm1"> -> markers
  IgnoredAttributes,     // draft attributes without a 1.0 equivalent (handshape, shape, language ...)
  GeneratedId,           // block or behaviour without id in an old dialect
  DuplicateId,           // Greta: duplicate id renamed id#2
  SelfReference,         // SmartBody end="start+5"
  NegativeTime,          // Greta negative start times kept as constraints
  Count,
};

struct BmlContext {
  BmlContext(const XmlSource& s, const ReadOptions& o, Diagnostics& d) : src(s), options(o), out(d) {}
  const XmlSource& src;
  const ReadOptions& options;
  Diagnostics& out;
  BmlDialect dialect = BmlDialect::Bml10;
  std::bitset<static_cast<size_t>(Rewrite::Count)> reported;

  // The block being read.
  std::string block_id;
  std::string character;

  bool legacy() const { return dialect != BmlDialect::Bml10; }
  // Element whose namespace makes it a BML element in this document (core, or un-prefixed in an
  // old dialect, or the core-extensions namespace).
  bool isBmlElement(pugi::xml_node node) const;

  std::string feedbackId(std::string_view behavior_id) const {
    return behavior_id.empty() ? block_id : block_id + ":" + std::string(behavior_id);
  }
  void error(BmlWarning type, SourcePos pos, std::string message, std::string_view behavior_id = {});
  void warning(BmlWarning type, SourcePos pos, std::string message, std::string_view behavior_id = {});
  // Warning with a project code and no BML type: reaches standard error and JSON only.
  void note(std::string code, SourcePos pos, std::string message, std::string_view behavior_id = {});
  // Reports a dialect rewrite the first time its kind occurs in the document.
  void rewrite(Rewrite kind, SourcePos pos, std::string_view message);
};

// Per-block bookkeeping for id checks and reference resolution.
struct BlockState {
  Block& block;
  std::unordered_set<std::string> ids;      // every behaviour id seen (core, custom, dropped)
  std::unordered_set<std::string> dropped;  // ids of behaviours dropped while reading
  std::unordered_set<std::string> skipped;  // ids of skipped custom / unsupported behaviours
  std::unordered_map<std::string, int> generated;  // element name -> count, for generated ids
  bool required_failed = false;  // a behaviour or constraint inside <required> was dropped
  size_t elements = 0;           // child elements read so far (for the size cap)
  bool capped = false;           // the size cap was reached and reported
  explicit BlockState(Block& b) : block(b) {}
};

// Sync point attribute names of BML 1.0 (and their draft spellings, mapped).
std::string_view syncAttributeName(std::string_view attribute, bool legacy);

// bml_behaviors.cpp
// Reads one behaviour element in a BML namespace. Returns false when the element is not a
// behaviour this reader knows (the caller then reports BEHAVIOR_TYPE_NOT_SUPPORTED).
bool readBehaviorElement(BmlContext& ctx, BlockState& state, pugi::xml_node el, bool required);
// Reads a sync reference attribute value; reports and returns false when it is invalid.
bool readSyncRefValue(BmlContext& ctx, std::string_view text, SourcePos pos, std::string_view own_id,
                      SyncRef& out, std::string_view behavior_id);

// bml_speech.cpp
// Fills text, markers and audio_ref of a speech behaviour. Returns false (diagnosed) when the
// speech cannot be read.
bool readSpeechContent(BmlContext& ctx, pugi::xml_node el, Behavior& out_beh);

// bml_constraints.cpp
void readConstraintElement(BmlContext& ctx, BlockState& state, pugi::xml_node el, bool required);
// Checks every reference of the block against its behaviours; drops what cannot be resolved,
// to a fixed point (a behaviour tied to a dropped one is dropped too). Returns false when the
// block fails as a whole (something inside <required> was dropped).
bool resolveBlockReferences(BmlContext& ctx, BlockState& state);

}  // namespace anima::markup::detail
