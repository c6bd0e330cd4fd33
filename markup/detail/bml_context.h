#pragma once
// Private to the BML reader (bml_reader.cpp, bml_behaviors.cpp, bml_speech.cpp,
// bml_constraints.cpp): the state of one document and one block while they are read.

#include <bitset>
#include <forward_list>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "markup/detail/xml_source.h"
#include "markup/ir.h"
#include "markup/reader.h"

namespace anima::markup::detail {

inline constexpr std::string_view kBmlNamespace = "http://www.bml-initiative.org/bml/bml-1.0";
inline constexpr std::string_view kCoreExtensionsNamespace = "http://www.bml-initiative.org/bml/coreextensions-1.0";
inline constexpr std::string_view kMindmakersNamespace = "http://www.mindmakers.org/projects/BML";
inline constexpr std::string_view kMindmakersXsdNamespace = "org.mindmakers.bml";

// Which flavour of BML a document is written in (bml-1.0.md §12). Decided once per document.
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

  // The root's default namespace when the root has no prefix (readBml looks it up anyway), so
  // that reading the children of a root <bml> does not look it up again.
  pugi::xml_node unprefixed_root;
  std::string_view root_default_ns;

  // The block being read: views of its id and character (of the id being generated, while
  // its note is reported).
  std::string_view block_id;
  std::string_view character;

  bool legacy() const { return dialect != BmlDialect::Bml10; }
  // Element whose namespace makes it a BML element in this document (core, or un-prefixed in an
  // old dialect, or the core-extensions namespace).
  bool isBmlElement(pugi::xml_node node) const;
  // Same, for a child (its name prefixed or not) of an element whose default namespace is
  // parent_default_ns, given the value of its own first xmlns= attribute (null when it has none).
  bool isBmlElement(pugi::xml_node node, bool prefixed, std::string_view parent_default_ns,
                    const char* own_xmlns) const;
  // Same, for an element whose namespace is ns.
  bool isBmlNamespace(pugi::xml_node node, std::string_view ns) const;

  std::string feedbackId(std::string_view behavior_id) const {
    std::string id(block_id);
    if (!behavior_id.empty()) {
      id += ':';
      id += behavior_id;
    }
    return id;
  }
  void error(BmlWarning type, SourcePos pos, std::string message, std::string_view behavior_id = {});
  void warning(BmlWarning type, SourcePos pos, std::string message, std::string_view behavior_id = {});
  // Warning with a project code and no BML type: reaches standard error and JSON only.
  void note(std::string code, SourcePos pos, std::string message, std::string_view behavior_id = {});
  // Reports a dialect rewrite the first time its kind occurs in the document.
  void rewrite(Rewrite kind, SourcePos pos, std::string_view message);
};

// A set of ids without an allocation per id: views searched linearly while the set is small
// (the first kInline in the set itself, no allocation at all), hashed once it grows (so a block
// of 50,000 behaviours stays linear). A view must outlive the set: the document's own bytes
// (XmlSource keeps them) or a string given to insertCopy.
class IdSet {
 public:
  // The inline part here, small enough to be inlined where it is asked (forced: the readers'
  // large functions are past the compiler's own limit); the rest out of line.
  [[gnu::always_inline]] bool contains(std::string_view id) const {
    if (hashed_) return hashed_->count(id) != 0;
    const uint32_t key = keyOf(id);
    for (size_t i = 0; i < inline_count_; ++i)
      if (keys_[i] == key && sameName(inline_[i].view(), id)) return true;
    return !views_.empty() && containsMore(id);
  }
  // The view is stored as is; false when the id was already there.
  bool insert(std::string_view id) {
    if (contains(id)) return false;
    add(id);
    return true;
  }
  // Stores a copy of the id.
  bool insertCopy(std::string_view id) {
    if (contains(id)) return false;
    insertNewCopy(id);
    return true;
  }
  // The same for an id the caller has just found absent (no second search).
  void insertNew(std::string_view id) { add(id); }
  void insertNewCopy(std::string_view id) {
    owned_.emplace_front(id);
    add(owned_.front());
  }

 private:
  static constexpr size_t kInline = 8;
  static constexpr size_t kLinear = 24;
  // Length and three bytes: ids of a block nearly always differ in it, so the inline ids are
  // told apart by one integer compare each.
  static uint32_t keyOf(std::string_view id) {
    const size_t n = id.size();
    if (n == 0) return 0;
    return static_cast<uint32_t>(n & 0xFF) | static_cast<uint32_t>(static_cast<unsigned char>(id[0])) << 8 |
           static_cast<uint32_t>(static_cast<unsigned char>(id[n - 1])) << 16 |
           static_cast<uint32_t>(static_cast<unsigned char>(id[n / 2])) << 24;
  }
  void add(std::string_view id) {
    if (inline_count_ < kInline) {
      keys_[inline_count_] = keyOf(id);
      inline_[inline_count_++] = {id.data(), id.size()};
      return;
    }
    addMore(id);
  }
  bool containsMore(std::string_view id) const;  // in views_
  void addMore(std::string_view id);             // to views_ (and hashed_)
  // A trivial type, so that a set's unused entries are never initialised (a block makes four sets).
  struct View {
    const char* data;
    size_t size;
    std::string_view view() const { return {data, size}; }
  };
  View inline_[kInline];
  uint32_t keys_[kInline];  // keyOf(inline_[i])
  size_t inline_count_ = 0;
  std::vector<std::string_view> views_;  // after the first kInline
  // Made only for a set that grows past kLinear: a block has several sets, nearly all small.
  std::unique_ptr<std::unordered_set<std::string_view>> hashed_;
  std::forward_list<std::string> owned_;
};

// Per-block bookkeeping for id checks and reference resolution.
struct BlockState {
  Block& block;
  IdSet ids;      // every behaviour id seen (core, custom, dropped)
  IdSet dropped;  // ids of behaviours dropped while reading
  IdSet skipped;  // ids of skipped custom / unsupported behaviours
  std::unordered_map<std::string, int> generated;  // element name -> count, for generated ids
  bool required_failed = false;  // a behaviour or constraint inside <required> was dropped
  size_t elements = 0;           // child elements read so far (for the size cap)
  bool capped = false;           // the size cap was reached and reported
  explicit BlockState(Block& b) : block(b) {}
};

// What the walk over a block's children learns in one pass over an element's attributes, so
// that nothing looks an attribute up by name (a linear scan each time) or measures a name again
// afterwards.
// Plain pointers and a length, not a string_view: a trivial type, so that the entries an
// element does not use are never initialised.
struct AttributeEntry {
  const char* name_data;  // in the parsed buffer
  size_t name_size;
  const char* value_data;  // NUL-terminated, in the parsed buffer
  size_t value_size;
  std::string_view name() const { return {name_data, name_size}; }
  std::string_view value() const { return {value_data, value_size}; }
};
struct ElementAttributes {
  const char* xmlns = nullptr;  // value of the first xmlns=, or null when there is none
  std::string_view id;          // value of the first id=; data() is null when there is none
  size_t sync_like = 0;         // attributes that may be sync points (an upper bound, for reserve)

  // Every attribute in document order.
  std::span<const AttributeEntry> all() const {
    return more_.empty() ? std::span<const AttributeEntry>(inline_, count_) : std::span<const AttributeEntry>(more_);
  }
  void add(const AttributeEntry& entry) {
    if (count_ < kInline) {
      inline_[count_++] = entry;
      return;
    }
    if (more_.empty()) more_.assign(inline_, inline_ + kInline);
    more_.push_back(entry);
  }

 private:
  static constexpr size_t kInline = 12;  // a behaviour rarely has more; the rest go to more_
  AttributeEntry inline_[kInline];
  size_t count_ = 0;
  std::vector<AttributeEntry> more_;
};
void scanAttributes(pugi::xml_node el, ElementAttributes& out);

// bml_behaviors.cpp
// Reads one behaviour element in a BML namespace. Returns false when the element is not a
// behaviour this reader knows (the caller then reports BEHAVIOR_TYPE_NOT_SUPPORTED).
// local is the element's name without prefix.
bool readBehaviorElement(BmlContext& ctx, BlockState& state, pugi::xml_node el, std::string_view local,
                         bool required, const ElementAttributes& attrs);

// bml_speech.cpp
// Fills text, markers and audio_ref of a speech behaviour. Returns false (diagnosed) when the
// speech cannot be read. ref: the element's first ref= (pre-1.0 audio), null when it has none.
bool readSpeechContent(BmlContext& ctx, pugi::xml_node el, const AttributeEntry* ref, Behavior& out_beh);

// bml_constraints.cpp
// attrs: the element's attributes, as readChildren scanned them.
void readConstraintElement(BmlContext& ctx, BlockState& state, pugi::xml_node el, bool required,
                           const ElementAttributes& attrs);
// Checks every reference of the block against its behaviours; drops what cannot be resolved,
// to a fixed point (a behaviour tied to a dropped one is dropped too). Returns false when the
// block fails as a whole (something inside <required> was dropped).
bool resolveBlockReferences(BmlContext& ctx, BlockState& state);

}  // namespace anima::markup::detail
