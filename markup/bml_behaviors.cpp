// BML 1.0 core behaviours: element -> type, attributes -> lexeme, params and sync bindings, with
// the draft-1.0 / Vienna / Greta / SmartBody spellings rewritten on the way (bml-1.0.md §4, §12).
#include <algorithm>
#include <array>
#include <optional>
#include <string>

#include "markup/behavior_types.h"
#include "markup/detail/bml_context.h"
#include "markup/sync_ref.h"

namespace anima::markup::detail {
namespace {

enum class Kind : uint8_t { Text, Enum, Number, Integer };

struct ParamSpec {
  std::string_view name;
  Kind kind;
  std::string_view fallback;  // default text; empty = none
  std::optional<double> fallback_number = std::nullopt;  // parseNumber(fallback)
};

constexpr ParamSpec kMode{"mode", Kind::Enum, ""};
constexpr ParamSpec kTarget{"target", Kind::Text, ""};
constexpr ParamSpec kAmount{"amount", Kind::Number, "0.5", 0.5};
constexpr std::array kGestureParams{kMode};
constexpr std::array kPointingParams{kTarget, kMode};
constexpr std::array kHeadParams{ParamSpec{"repetition", Kind::Integer, "1", 1.0}, kAmount};
constexpr std::array kTargetOnly{kTarget};
constexpr std::array kGazeParams{kTarget, ParamSpec{"influence", Kind::Enum, ""},
                                 ParamSpec{"offsetAngle", Kind::Number, "0", 0.0},
                                 ParamSpec{"offsetDirection", Kind::Enum, "NONE"}};
constexpr std::array kFaceLexemeParams{kAmount};
constexpr std::array kFaceFacsParams{ParamSpec{"au", Kind::Integer, ""}, ParamSpec{"side", Kind::Enum, "BOTH"}, kAmount};
constexpr std::array kFaceParams{kAmount, ParamSpec{"overshoot", Kind::Number, "0", 0.0}};
constexpr std::array kLocomotionParams{kTarget, ParamSpec{"manner", Kind::Enum, "WALK"}};
constexpr std::array kWaitParams{ParamSpec{"max-wait", Kind::Number, ""}, ParamSpec{"duration", Kind::Number, ""}};

std::span<const ParamSpec> paramSpecs(BehaviorType type) {
  switch (type) {
    case BehaviorType::Gesture: return kGestureParams;
    case BehaviorType::Pointing: return kPointingParams;
    case BehaviorType::Head: return kHeadParams;
    case BehaviorType::HeadDirectionShift: return kTargetOnly;
    case BehaviorType::Gaze:
    case BehaviorType::GazeShift: return kGazeParams;
    case BehaviorType::FaceLexeme:
    case BehaviorType::FaceShift: return kFaceLexemeParams;
    case BehaviorType::FaceFacs: return kFaceFacsParams;
    case BehaviorType::Face: return kFaceParams;
    case BehaviorType::Locomotion: return kLocomotionParams;
    case BehaviorType::Wait: return kWaitParams;
    case BehaviorType::Speech:
    case BehaviorType::Posture:
    case BehaviorType::PostureShift: return {};
  }
  return {};
}

bool hasLexeme(BehaviorType t) {
  return t == BehaviorType::Gesture || t == BehaviorType::Head || t == BehaviorType::FaceLexeme ||
         t == BehaviorType::FaceShift;
}
bool needsTarget(BehaviorType t) {
  return t == BehaviorType::Pointing || t == BehaviorType::Gaze || t == BehaviorType::GazeShift ||
         t == BehaviorType::HeadDirectionShift || t == BehaviorType::Locomotion;
}

// Draft attributes that have no BML 1.0 equivalent: ignored with one dialect note.
constexpr std::array<std::string_view, 30> kIgnoredDraftAttributes = {
    "handshape", "extendedfingerdirection", "palmdirection", "movementdirection", "trajectory",
    "twohanded", "location_vertical", "location_horizontal", "location_distance", "amplitude", "power",
    "polarangle", "eyebrow-shape", "separation", "lid", "mouth-shape", "shape", "part", "facing",
    "leaning", "proximity", "dynamic", "velocity", "language", "voice", "level", "prestroke_hold",
    "poststroke_hold", "name", "articulation"};

bool isIgnoredDraftAttribute(std::string_view name) {
  return std::find(kIgnoredDraftAttributes.begin(), kIgnoredDraftAttributes.end(), name) !=
         kIgnoredDraftAttributes.end();
}

std::string trimmed(std::string_view s) { return normaliseSpace(s); }

// BML 1.0 gaze influence. NECK, the draft value the peer suites use, is read as HEAD without a
// warning (bml/EXPECTATIONS.md §1, decision).
void canonicaliseInfluence(std::string& upper) {
  if (upper == "NECK") upper = "HEAD";
}

// Draft gaze modality -> BML 1.0 influence (bml-1.0.md §12; NECK then reads as HEAD).
std::string modalityToInfluence(std::string upper) {
  if (upper == "HEAD" || upper == "NECK") return "HEAD";
  if (upper == "TORSO") return "WAIST";
  if (upper == "LEGS") return "WHOLE";
  return upper;
}

std::string handToMode(std::string upper) {
  if (upper == "LEFT") return "LEFT_HAND";
  if (upper == "RIGHT") return "RIGHT_HAND";
  if (upper == "BOTH") return "BOTH_HANDS";
  return upper;
}

// Draft <face type=EYEBROWS|MOUTH|EYELIDS ...> -> faceLexeme lexeme; empty when unknown.
std::string draftFaceLexeme(pugi::xml_node el) {
  std::string type = toUpper(trimmed(el.attribute("type").value()));
  if (type == "MOUTH") {
    std::string shape = toUpper(trimmed(el.attribute("mouth-shape").value()));
    if (shape == "SMILE" || shape == "LAUGH") return "RAISE_MOUTH_CORNERS";
    if (shape == "FROWN") return "LOWER_MOUTH_CORNERS";
    if (shape == "PUCKER") return "OPEN_LIPS";
  } else if (type == "EYEBROWS") {
    std::string shape = toUpper(trimmed(el.attribute("eyebrow-shape").value()));
    if (shape == "POINTUP") return "RAISE_BROWS";
    if (shape == "POINTDOWN") return "LOWER_BROWS";
    if (shape == "FLAT") return "OBLIQUE_BROWS";
  } else if (type == "EYELIDS") {
    return "CLOSE_EYES";
  }
  return {};
}

// Whether the behaviour has no parameter named name, or has it empty.
bool emptyParam(const Behavior& beh, std::string_view name) {
  const Param* p = beh.param(name);
  return !p || p->text.empty();
}

// The parameter named name, added when the behaviour has none yet.
Param& paramSlot(Behavior& beh, std::string_view name) {
  for (Param& p : beh.params)
    if (sameName(p.name, name)) return p;
  Param& p = beh.params.emplace_back();
  setText(p.name, name);
  return p;
}

void setParam(Behavior& beh, std::string_view name, std::string_view text, std::optional<double> number) {
  Param& p = paramSlot(beh, name);
  setText(p.text, text);
  p.numeric = number.has_value();
  p.number = number.value_or(0.0);
}

// Reads one parameter value; false (diagnosed) when a number does not parse.
// The attribute's position is computed only for a diagnostic.
bool readParam(BmlContext& ctx, const ParamSpec& spec, pugi::xml_node el, const AttributeEntry& attr, Behavior& beh) {
  std::string scratch;
  const std::string_view text = normalisedView(attr.value(), scratch);
  switch (spec.kind) {
    case Kind::Text: setParam(beh, spec.name, text, std::nullopt); return true;
    case Kind::Enum: {
      Param& p = paramSlot(beh, spec.name);
      assignUpper(p.text, text);
      if (sameName(spec.name, "influence")) canonicaliseInfluence(p.text);
      p.numeric = false;
      p.number = 0.0;
      return true;
    }
    case Kind::Number:
      if (std::optional<double> v = parseNumber(text)) {
        setParam(beh, spec.name, text, *v);
        return true;
      }
      ctx.error(BmlWarning::PARSING_FAILURE, ctx.src.posOfName(attr.name_data, el),
                std::string(spec.name) + "=\"" + std::string(text) + "\" is not a finite number; behaviour dropped", beh.id);
      return false;
    case Kind::Integer: {
      std::optional<long> v = canonicalInteger(text);
      const bool canonical = v.has_value();  // then text is std::to_string(*v)
      if (!canonical) v = parseInteger(text);
      bool ok = v && *v >= 0 && *v <= 1000000 && (!sameName(spec.name, "repetition") || *v >= 1);
      if (ok) {
        if (canonical) setParam(beh, spec.name, text, static_cast<double>(*v));
        else setParam(beh, spec.name, std::to_string(*v), static_cast<double>(*v));
        return true;
      }
      // A fraction of a repetition, as SmartBody writes it (repeats="0.5": half a nod), is
      // realized as that part of the last cycle, with a warning.
      if (sameName(spec.name, "repetition")) {
        if (std::optional<double> f = parseNumber(text); f && *f > 0.0 && *f <= 1000000.0) {
          setParam(beh, spec.name, text, *f);
          ctx.note("FRACTIONAL_REPETITION", ctx.src.posOfName(attr.name_data, el),
                   "repetition=\"" + std::string(text) + "\" is not a whole number; the last repetition is realized in part",
                   beh.id);
          return true;
        }
      }
      ctx.error(BmlWarning::PARSING_FAILURE, ctx.src.posOfName(attr.name_data, el),
                std::string(spec.name) + "=\"" + std::string(text) + "\" is not a valid integer; behaviour dropped", beh.id);
      return false;
    }
  }
  return false;
}

const ParamSpec* findSpec(std::span<const ParamSpec> specs, std::string_view name) {
  for (const ParamSpec& s : specs)
    if (sameName(s.name, name)) return &s;
  return nullptr;
}

// Element name (and, in old dialects, its type=) -> behaviour type.
std::optional<BehaviorType> elementType(BmlContext& ctx, pugi::xml_node el, std::string_view local) {
  std::optional<BehaviorType> type = behaviorTypeFromName(local);
  // USC/ICT speech output (SmartBody's prerecorded speech): <lips viseme articulation start
  // ready relax end/> is a viseme on the face.
  if (!type && sameName(local, "lips")) return BehaviorType::Face;
  if (!ctx.legacy()) return type;
  std::string draft_type = toUpper(trimmed(el.attribute("type").value()));
  if (type == BehaviorType::Gesture && draft_type == "POINT") {
    ctx.rewrite(Rewrite::GesturePoint, ctx.src.pos(el), "<gesture type=\"POINT\"> read as <pointing>");
    return BehaviorType::Pointing;
  }
  if (type == BehaviorType::Face && draft_type == "FACS") {
    ctx.rewrite(Rewrite::FaceFacs, ctx.src.pos(el), "<face type=\"FACS\" au side amount> read as <faceFacs>");
    return BehaviorType::FaceFacs;
  }
  if (type == BehaviorType::Face && !draft_type.empty()) return BehaviorType::FaceLexeme;
  return type;
}

void readPostureChildren(pugi::xml_node el, Behavior& beh) {
  for (pugi::xml_node c = el.first_child(); c; c = c.next_sibling()) {
    if (c.type() != pugi::node_element) continue;
    std::string_view local = localName(c.name());
    if (local == "stance" && !beh.param("stance")) {
      setParam(beh, "stance", toUpper(trimmed(c.attribute("type").value())), std::nullopt);
    } else if (local == "pose") {
      pugi::xml_attribute part = c.attribute("part");
      if (!part) part = c.attribute("type");
      std::string key = "pose." + toUpper(trimmed(part.value()));
      setParam(beh, key, toUpper(trimmed(c.attribute("lexeme").value())), std::nullopt);
    }
  }
}

void readFaceLexemeChild(pugi::xml_node el, Behavior& beh) {
  for (pugi::xml_node c = el.first_child(); c; c = c.next_sibling()) {
    if (c.type() != pugi::node_element || localName(c.name()) != "lexeme") continue;
    beh.lexeme = toUpper(trimmed(c.attribute("lexeme").value()));
    if (std::optional<double> a = parseNumber(c.attribute("amount").value()))
      setParam(beh, "amount", trimmed(c.attribute("amount").value()), *a);
    return;
  }
}

// Sync point attribute names of BML 1.0 (and their draft spellings, mapped); empty for any
// other name. In this file only, so that it is inlined where every attribute asks it.
std::string_view syncAttributeName(std::string_view attribute, bool legacy) {
  static constexpr std::array<std::string_view, 8> kSync = {"start", "ready", "strokeStart", "stroke",
                                                            "strokeEnd", "relax", "end", "attackPeak"};
  // By length first: most attributes are not sync points, and a length rules them out.
  switch (attribute.size()) {
    case 3: if (sameName(attribute, "end")) return kSync[6]; break;
    case 5:
      if (sameName(attribute, "start")) return kSync[0];
      if (sameName(attribute, "ready")) return kSync[1];
      if (sameName(attribute, "relax")) return kSync[5];
      break;
    case 6: if (sameName(attribute, "stroke")) return kSync[3]; break;
    case 9: if (sameName(attribute, "strokeEnd")) return kSync[4]; break;
    case 10: if (sameName(attribute, "attackPeak")) return kSync[7]; break;
    case 11: if (sameName(attribute, "strokeStart")) return kSync[2]; break;
    default: break;
  }
  if (legacy) {
    if (attribute == "stroke_start") return "strokeStart";
    if (attribute == "stroke_end") return "strokeEnd";
    if (attribute == "attack_peak") return "attackPeak";
  }
  return {};
}

// readSyncRefValue past its common case (a valid reference, not before the block start): the
// SmartBody self-relative form and the diagnostics. ok and error: what parseSyncRef made of text.
[[gnu::noinline]] bool readSyncRefValueRare(BmlContext& ctx, std::string_view text, SourcePos pos,
                                            std::string_view own_id, SyncRef& out, std::string_view behavior_id,
                                            bool ok, const std::string& error) {
  if (!ok && ctx.dialect == BmlDialect::SmartBody && !own_id.empty() &&
      text.find(':') == std::string_view::npos) {
    std::string qualified = std::string(own_id) + ":" + std::string(text);
    std::string ignored;
    if (parseSyncRef(qualified, out, ignored)) {
      ok = true;
      ctx.rewrite(Rewrite::SelfReference, pos, "self-relative reference \"" + std::string(text) +
                                                   "\" read as \"" + qualified + "\"");
    }
  }
  if (!ok) {
    ctx.error(BmlWarning::PARSING_FAILURE, pos,
              "invalid sync reference \"" + trimmed(text) + "\": " + error + "; behaviour dropped", behavior_id);
    return false;
  }
  if (out.isBlockStart() && out.offset_s < 0) {
    if (ctx.dialect == BmlDialect::Mindmakers) {
      ctx.rewrite(Rewrite::NegativeTime, pos, "negative times kept as constraints; the block is shifted to start at 0");
      return true;
    }
    ctx.error(BmlWarning::PARSING_FAILURE, pos,
              "time " + trimmed(text) + " lies before the block start; behaviour dropped", behavior_id);
    return false;
  }
  return true;
}

// Reads a sync reference attribute value; reports and returns false when it is invalid. The
// common case here, small enough to be inlined into readBehaviorElement; the rest out of line.
bool readSyncRefValue(BmlContext& ctx, std::string_view text, SourcePos pos, std::string_view own_id,
                      SyncRef& out, std::string_view behavior_id) {
  std::string error;
  out.pos = pos;
  const bool ok = parseSyncRef(text, out, error);
  if (ok && !(out.isBlockStart() && out.offset_s < 0)) return true;
  return readSyncRefValueRare(ctx, text, pos, own_id, out, behavior_id, ok, error);
}

// Where the id attribute's name starts (DESIGN.md: a diagnostic points at the attribute at
// fault); fallback when the element has no id attribute.
SourcePos idAttributePos(const BmlContext& ctx, pugi::xml_node el, const ElementAttributes& attrs, SourcePos fallback) {
  for (const AttributeEntry& entry : attrs.all())
    if (sameName(entry.name(), "id")) return ctx.src.posOfName(entry.name_data, el);
  return fallback;
}

}  // namespace

bool readBehaviorElement(BmlContext& ctx, BlockState& state, pugi::xml_node el, std::string_view local,
                         bool required, const ElementAttributes& attrs) {
  std::optional<BehaviorType> type = elementType(ctx, el, local);
  if (!type) return false;
  // Built in place; popped again when it is dropped.
  std::vector<Behavior>& list = state.block.behaviors;
  Behavior& beh = list.emplace_back();
  beh.type = *type;
  beh.pos = ctx.src.posOfElement(el, local.data());  // the '<' is found stepping back over any prefix
  beh.required = required;

  const std::string_view raw_id = attrs.id.data() ? attrs.id : "";  // lives as long as the source
  // The id as stored in the sets: a view of the document's bytes when it is the attribute as
  // written (the common case: normalisedView gives raw_id itself), else a copy.
  bool id_is_raw;
  {
    std::string scratch;
    const std::string_view id = normalisedView(raw_id, scratch);
    id_is_raw = id.data() == raw_id.data();
    setText(beh.id, id);
  }
  if (beh.id.empty()) {
    if (!ctx.legacy()) {
      ctx.error(BmlWarning::PARSING_FAILURE, beh.pos,
                "<" + std::string(local) + "> has no id (required attribute); behaviour dropped");
      if (required) state.required_failed = true;
      list.pop_back();
      return true;
    }
    int n = ++state.generated[std::string(local)];
    beh.id = "anima-" + std::string(local) + "-" + std::to_string(n);
    id_is_raw = false;
    while (state.ids.contains(beh.id)) beh.id += "'";
    ctx.rewrite(Rewrite::GeneratedId, beh.pos, "behaviours without id get generated ids (first: \"" + beh.id + "\")");
  } else if (state.ids.contains(beh.id)) {
    if (ctx.dialect != BmlDialect::Mindmakers) {
      ctx.error(BmlWarning::PARSING_FAILURE, idAttributePos(ctx, el, attrs, beh.pos),
                "duplicate behaviour id \"" + beh.id + "\"; this one dropped", beh.id);
      if (required) state.required_failed = true;
      list.pop_back();
      return true;
    }
    std::string renamed;
    for (int k = 2; renamed.empty() || state.ids.contains(renamed); ++k) renamed = beh.id + "#" + std::to_string(k);
    ctx.note("DUPLICATE_ID_RENAMED", beh.pos, "duplicate behaviour id \"" + beh.id + "\" renamed \"" + renamed +
                                                  "\"; references bind to the first", renamed);
    beh.id = renamed;
    id_is_raw = false;
  }
  // Every branch above leaves an id that is not in the set yet.
  if (id_is_raw) state.ids.insertNew(raw_id);
  else state.ids.insertNewCopy(beh.id);
  const std::span<const ParamSpec> specs = paramSpecs(beh.type);
  if (!specs.empty()) beh.params.reserve(specs.size());
  if (attrs.sync_like > 0) beh.syncs.reserve(std::min<size_t>(attrs.sync_like, 8));

  bool ok = true;
  const bool lips = sameName(local, "lips");
  // Draft type= (old dialects only: BML 1.0 has no type attribute on these elements).
  std::string draft_type = ctx.legacy() ? toUpper(trimmed(el.attribute("type").value())) : std::string();
  const AttributeEntry* audio_ref = nullptr;  // a speech's first ref=
  for (const AttributeEntry& entry : attrs.all()) {
    const std::string_view name = entry.name();
    if (sameName(name, "id") || sameName(name, "xmlns")) continue;
    // The attribute's position, computed only where it is kept (a sync binding) or reported.
    const auto apos = [&] { return ctx.src.posOfName(name.data(), el); };
    // Prefixed names (custom attributes) are recognised after the names below, none of which
    // has a prefix, so that the common case scans no name for ':'.
    if (lips && sameName(name, "viseme")) {
      std::string scratch;
      setParam(beh, "viseme", std::string(normalisedView(entry.value(), scratch)), std::nullopt);
      continue;
    }
    if (lips && sameName(name, "articulation")) {
      const std::optional<double> v = parseNumber(trimmed(entry.value()));
      if (!v || *v < 0.0) {
        ctx.error(BmlWarning::PARSING_FAILURE, apos(), "articulation=\"" + std::string(entry.value()) + "\" is not a number >= 0; behaviour dropped", beh.id);
        ok = false;
        continue;
      }
      setParam(beh, "amount", std::string(trimmed(entry.value())), std::min(*v, 1.0));
      continue;
    }
    // A viseme's ready and relax are its start and end in this format: its shape is the face's
    // (coarticulation), so only start and end are bound, leaving the phases free to be short.
    if (lips && (sameName(name, "ready") || sameName(name, "relax"))) continue;
    if (std::string_view sync = syncAttributeName(name, ctx.legacy()); !sync.empty()) {
      const SourcePos spos = apos();
      if (sync.size() != name.size())  // a draft spelling, renamed (its '_' dropped)
        ctx.rewrite(Rewrite::SnakeCaseSync, spos, std::string(name) + "= read as " + std::string(sync) + "=");
      if (!hasDefaultSyncPoint(beh.type, sync)) {
        ctx.warning(BmlWarning::CUSTOM_ATTRIBUTE_NOT_SUPPORTED, spos,
                    "<" + std::string(behaviorTypeName(beh.type)) + "> has no sync point " + std::string(sync) +
                        "; attribute ignored", beh.id);
        ctx.out.items().back().code = "UNKNOWN_SYNC_POINT";
        continue;
      }
      SyncBinding& binding = beh.syncs.emplace_back();
      setText(binding.sync, sync);
      binding.pos = spos;
      if (!readSyncRefValue(ctx, entry.value(), spos, beh.id, binding.ref, beh.id)) {
        beh.syncs.pop_back();
        ok = false;
        continue;
      }
      continue;
    }
    if (sameName(name, "lexeme") && (hasLexeme(beh.type) || beh.type == BehaviorType::Face)) {
      std::string scratch;
      assignUpper(beh.lexeme, normalisedView(entry.value(), scratch));
      if (ctx.dialect == BmlDialect::SmartBody && beh.type == BehaviorType::Gesture && !draft_type.empty()) {
        beh.lexeme += "_" + draft_type;
        ctx.rewrite(Rewrite::TypeToLexeme, apos(), "SmartBody <gesture lexeme=L type=T> read as lexeme L_T");
      }
      continue;
    }
    if (const ParamSpec* spec = findSpec(specs, name)) {
      ok = readParam(ctx, *spec, el, entry, beh) && ok;
      continue;
    }
    if (beh.type == BehaviorType::Speech && (sameName(name, "ref") || sameName(name, "text") || sameName(name, "type"))) {
      if (!audio_ref && sameName(name, "ref")) audio_ref = &entry;
      continue;
    }
    if (localName(name).size() != name.size()) {
      if (name.starts_with("xmlns:") || name.starts_with("xml:")) continue;
      ctx.warning(BmlWarning::CUSTOM_ATTRIBUTE_NOT_SUPPORTED, apos(),
                  "custom attribute " + std::string(name) + " is not supported; ignored", beh.id);
      continue;
    }
    if (ctx.legacy()) {
      // Draft 1.0, Vienna, Greta and SmartBody spellings.
      std::string upper = toUpper(trimmed(entry.value()));
      if (name == "type") {
        if (beh.type == BehaviorType::Gesture || beh.type == BehaviorType::Head) {
          if (ctx.dialect == BmlDialect::SmartBody && beh.type == BehaviorType::Gesture && el.attribute("lexeme")) continue;
          if (!el.attribute("lexeme") && !(beh.type == BehaviorType::Head && el.attribute("rotation"))) beh.lexeme = upper;
          ctx.rewrite(Rewrite::TypeToLexeme, apos(), "type= read as lexeme=");
        } else if (beh.type == BehaviorType::Gaze || beh.type == BehaviorType::GazeShift) {
          ctx.rewrite(Rewrite::GazeModality, apos(), "gaze type/modality/offsetangle/offsetdirection read as influence/offsetAngle/offsetDirection");
        } else if (beh.type == BehaviorType::FaceLexeme && local == "face") {
          beh.lexeme = draftFaceLexeme(el);
          ctx.rewrite(Rewrite::FaceLexeme, apos(), "<face type=EYEBROWS|MOUTH|EYELIDS> read as <faceLexeme>");
        } else if (beh.type != BehaviorType::Pointing && beh.type != BehaviorType::FaceFacs) {
          ctx.rewrite(Rewrite::IgnoredAttributes, apos(), "draft attribute type= on <" + std::string(local) + "> has no BML 1.0 equivalent; ignored");
        }
        continue;
      }
      if (name == "hand" && (beh.type == BehaviorType::Gesture || beh.type == BehaviorType::Pointing)) {
        setParam(beh, "mode", handToMode(upper), std::nullopt);
        ctx.rewrite(Rewrite::HandToMode, apos(), "hand=LEFT|RIGHT|BOTH read as mode=LEFT_HAND|RIGHT_HAND|BOTH_HANDS");
        continue;
      }
      if (beh.type == BehaviorType::Head && (name == "action" || name == "rotation")) {
        // Draft 1.0 also names the rotation by its axis: about X (pitch) is a nod, about Y
        // (yaw) a shake, about Z (roll) a tilt.
        if (name == "rotation" && !el.attribute("lexeme"))
          beh.lexeme = upper == "X" ? "NOD" : upper == "Y" ? "SHAKE" : upper == "Z" ? "TILT" : upper;
        ctx.rewrite(Rewrite::HeadRotation, apos(), "<head action=\"ROTATION\" rotation=X> read as <head lexeme=X>");
        continue;
      }
      if (name == "repeats" && beh.type == BehaviorType::Head) {
        ctx.rewrite(Rewrite::Repeats, apos(), "repeats= read as repetition=");
        ok = readParam(ctx, kHeadParams[0], el, entry, beh) && ok;
        continue;
      }
      if ((beh.type == BehaviorType::Gaze || beh.type == BehaviorType::GazeShift) &&
          (name == "modality" || name == "offsetangle" || name == "offsetdirection")) {
        ctx.rewrite(Rewrite::GazeModality, apos(), "gaze type/modality/offsetangle/offsetdirection read as influence/offsetAngle/offsetDirection");
        if (name == "modality") setParam(beh, "influence", modalityToInfluence(upper), std::nullopt);
        else ok = readParam(ctx, kGazeParams[name == "offsetangle" ? 2 : 3], el, entry, beh) && ok;
        continue;
      }
      if ((beh.type == BehaviorType::Posture || beh.type == BehaviorType::PostureShift) && name == "stance") {
        setParam(beh, "stance", upper, std::nullopt);
        ctx.rewrite(Rewrite::PostureStance, apos(), "posture stance= read as <stance type>");
        continue;
      }
      if (beh.type == BehaviorType::FaceLexeme && local == "face" && (name == "side" || name == "au")) continue;
      if (isIgnoredDraftAttribute(name)) {
        ctx.rewrite(Rewrite::IgnoredAttributes, apos(), "draft attributes with no BML 1.0 equivalent are ignored (first: " + std::string(name) + "=)");
        continue;
      }
    }
    ctx.warning(BmlWarning::CUSTOM_ATTRIBUTE_NOT_SUPPORTED, apos(),
                "unknown attribute " + std::string(name) + " on <" + std::string(local) + ">; ignored", beh.id);
    ctx.out.items().back().code = "UNKNOWN_ATTRIBUTE";
  }

  if (beh.type == BehaviorType::Speech) ok = ok && readSpeechContent(ctx, el, audio_ref, beh);
  if (beh.type == BehaviorType::Posture || beh.type == BehaviorType::PostureShift) readPostureChildren(el, beh);
  if (beh.type == BehaviorType::Face && beh.lexeme.empty()) readFaceLexemeChild(el, beh);

  if (ok) {
    const char* missing = nullptr;
    if (hasLexeme(beh.type) && beh.lexeme.empty()) missing = "lexeme";
    else if (needsTarget(beh.type) && emptyParam(beh, "target")) {
      // Greta writes gazes that only turn away (offsetAngle, offsetDirection, no target): they
      // look along their offset from ahead, with a note.
      const bool turns_away = (beh.type == BehaviorType::Gaze || beh.type == BehaviorType::GazeShift) &&
                              beh.number("offsetAngle", 0.0) != 0.0;
      if (turns_away)
        ctx.note("GAZE_WITHOUT_TARGET", beh.pos, "<" + std::string(local) + "> has no target; it looks along its offset from ahead", beh.id);
      else
        missing = "target";
    }
    else if (beh.type == BehaviorType::FaceFacs && !beh.param("au")) missing = "au";
    else if ((beh.type == BehaviorType::Posture || beh.type == BehaviorType::PostureShift) && !beh.param("stance"))
      missing = "<stance type>";
    if (missing) {
      if (beh.type == BehaviorType::FaceLexeme && local == "face") {
        ctx.warning(BmlWarning::CANNOT_CREATE_BEHAVIOR, beh.pos,
                    "draft <face type=\"" + draft_type + "\"> has no BML 1.0 face lexeme; behaviour dropped", beh.id);
      } else {
        ctx.error(BmlWarning::PARSING_FAILURE, beh.pos,
                  "<" + std::string(local) + "> needs " + missing + "; behaviour dropped", beh.id);
      }
      ok = false;
    }
  }
  if (!ok) {
    if (id_is_raw) state.dropped.insert(raw_id);
    else state.dropped.insertCopy(beh.id);
    if (required) state.required_failed = true;
    list.pop_back();
    return true;
  }
  for (const ParamSpec& spec : specs) {
    if (spec.fallback.empty() || beh.param(spec.name)) continue;
    Param& p = beh.params.emplace_back();  // absent, so appended as paramSlot would
    setText(p.name, spec.name);
    setText(p.text, spec.fallback);
    p.numeric = spec.fallback_number.has_value();
    p.number = spec.fallback_number.value_or(0.0);
  }
  return true;
}

}  // namespace anima::markup::detail
