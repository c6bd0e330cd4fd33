#pragma once
// Private to markup/: what the two MPML readers share (MPML3D in mpml_reader.cpp, lower-case
// MPML 1.0-3.0 / MPML-FLASH in mpml_classic.cpp): diagnostics, ids, seconds attributes and the
// placement of behaviours on a SMIL time base (fml_timebase.h).

#include <string>

#include "markup/detail/fml_timebase.h"
#include "markup/detail/readers.h"

namespace anima::markup::detail {

inline constexpr size_t kMpmlMaxBehaviors = 20000;

struct MpmlPlayed {
  Frontier end;
  bool any = false;
};

class MpmlBuilder {
 public:
  MpmlBuilder(const XmlSource& source, const ReadOptions& options, Diagnostics& out)
      : src(source), opt(options), out_(out) {}

  void warn(BmlWarning type, std::string code, SourcePos pos, std::string msg, const std::string& block_id = {}) {
    out_.report(Severity::Warning, type, std::move(code), opt.file, pos, std::move(msg),
                type == BmlWarning::None ? std::string() : block_id);
  }
  void error(BmlWarning type, SourcePos pos, std::string msg, const std::string& block_id = {}) {
    out_.report(Severity::Error, type, {}, opt.file, pos, std::move(msg), block_id);
  }
  SourcePos at(pugi::xml_node n) const { return src.pos(n); }
  SourcePos at(pugi::xml_node n, pugi::xml_attribute a) const { return src.pos(n, a); }

  // A new behaviour with the next stable id ("s<n>" for speech, "b<n>" otherwise), or false
  // when the document's behaviour limit is reached (warned once).
  bool make(Behavior& b, BehaviorType type, pugi::xml_node el, const std::string& character) {
    if (count_ >= kMpmlMaxBehaviors) {
      if (!limit_warned_)
        warn(BmlWarning::None, "LIMIT_EXCEEDED", at(src.root()),
             "more than " + std::to_string(kMpmlMaxBehaviors) + " behaviours; the rest is dropped");
      limit_warned_ = true;
      return false;
    }
    ++count_;
    b.type = type;
    b.pos = at(el);
    b.character = character;
    b.id = type == BehaviorType::Speech ? "s" + std::to_string(++speech_) : "b" + std::to_string(++other_);
    return true;
  }

  // Starts b on the time base, appends it to the block; the time base after it is its end.
  MpmlPlayed place(Behavior b, const Frontier& base, Block& block) {
    anchorAt(b, "start", base, 0.0, block);
    Frontier end{pointRef(b.id, "end")};
    block.behaviors.push_back(std::move(b));
    return {end, true};
  }

  std::string joinId() { return "j" + std::to_string(++join_); }

  // Seconds attribute: `s`/`ms` suffix, bare = seconds. nullopt when absent; unreadable or
  // negative values are warned and read as absent.
  std::optional<double> seconds(pugi::xml_node el, pugi::xml_attribute a) {
    if (!a) return std::nullopt;
    std::string_view v = a.value();
    while (!v.empty() && (v.back() == ' ' || v.back() == '\t')) v.remove_suffix(1);
    double scale = 1.0;
    if (v.size() >= 2 && v.substr(v.size() - 2) == "ms") {
      v.remove_suffix(2);
      scale = 0.001;
    } else if (!v.empty() && v.back() == 's') {
      v.remove_suffix(1);
    }
    std::optional<double> n = parseNumber(v);
    if (!n || *n < 0 || *n > 1e6) {
      warn(BmlWarning::None, "INVALID_VALUE", at(el, a),
           std::string(a.name()) + "=\"" + a.value() + "\" is not a time in seconds; ignored");
      return std::nullopt;
    }
    return *n * scale;
  }

  const XmlSource& src;
  const ReadOptions& opt;

 private:
  Diagnostics& out_;
  size_t count_ = 0;
  int speech_ = 0, other_ = 0, join_ = 0;
  bool limit_warned_ = false;
};

void readMpmlClassic(const XmlSource& source, const ReadOptions& options, Document& out_doc, Diagnostics& out);
void readMpml3d(const XmlSource& source, const ReadOptions& options, Document& out_doc, Diagnostics& out);

}  // namespace anima::markup::detail
