// MPML3D Action calls and the method table (detail/mpml_call.h). The signatures are Anima's
// (shared/reference/fml-vhml-mpml.md §5.3, tests/data/conformance/mpml/EXPECTATIONS.md): the
// original argument lists are not documented anywhere readable.
#include "markup/detail/mpml_call.h"

#include "markup/detail/text.h"

namespace anima::markup::detail {
namespace {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
bool isIdentStart(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; }
bool isIdentChar(char c) { return isIdentStart(c) || (c >= '0' && c <= '9'); }
bool isDigit(char c) { return c >= '0' && c <= '9'; }

class CallParser {
 public:
  explicit CallParser(std::string_view s) : s_(s) {}

  std::optional<Call> parse(std::string& error) {
    Call call;
    skipSpace();
    if (!ident(call.target)) return fail(error, "expected an entity name");
    if (!eat('.')) return fail(error, "expected '.' after '" + call.target + "'");
    if (!ident(call.method)) return fail(error, "expected a method name after '.'");
    skipSpace();
    if (!eat('(')) return fail(error, "expected '(' after '" + call.method + "'");
    skipSpace();
    if (!eat(')')) {
      for (;;) {
        skipSpace();
        CallArg arg;
        if (!argument(arg, error)) return std::nullopt;
        call.args.push_back(std::move(arg));
        skipSpace();
        if (eat(',')) continue;
        if (eat(')')) break;
        return fail(error, i_ >= s_.size() ? "missing ')'" : "expected ',' or ')'");
      }
    }
    skipSpace();
    eat(';');
    skipSpace();
    if (i_ != s_.size()) return fail(error, "unexpected text after the call");
    return call;
  }

 private:
  std::optional<Call> fail(std::string& error, std::string why) {
    error = std::move(why);
    return std::nullopt;
  }
  void skipSpace() {
    while (i_ < s_.size() && isSpace(s_[i_])) ++i_;
  }
  bool eat(char c) {
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  bool ident(std::string& out) {
    if (i_ >= s_.size() || !isIdentStart(s_[i_])) return false;
    size_t b = i_;
    while (i_ < s_.size() && isIdentChar(s_[i_])) ++i_;
    out.assign(s_.substr(b, i_ - b));
    return true;
  }
  bool argument(CallArg& arg, std::string& error) {
    if (i_ >= s_.size()) return bool(fail(error, "missing ')'"));
    char c = s_[i_];
    if (c == '"') {
      ++i_;
      arg.kind = CallArgKind::String;
      while (i_ < s_.size() && s_[i_] != '"') {
        if (s_[i_] == '\\' && i_ + 1 < s_.size()) ++i_;
        arg.text += s_[i_++];
      }
      if (!eat('"')) return bool(fail(error, "unterminated string"));
      return true;
    }
    if (isIdentStart(c)) {
      arg.kind = CallArgKind::Ident;
      ident(arg.text);
      return true;
    }
    if (c == '-' || c == '+' || c == '.' || isDigit(c)) {
      size_t b = i_;
      if (c == '-' || c == '+') ++i_;
      while (i_ < s_.size() && (isDigit(s_[i_]) || s_[i_] == '.')) ++i_;
      if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
        ++i_;
        if (i_ < s_.size() && (s_[i_] == '-' || s_[i_] == '+')) ++i_;
        while (i_ < s_.size() && isDigit(s_[i_])) ++i_;
      }
      arg.kind = CallArgKind::Number;
      arg.text.assign(s_.substr(b, i_ - b));
      std::optional<double> v = parseNumber(arg.text);
      if (!v) return bool(fail(error, "'" + arg.text + "' is not a number"));
      arg.number = *v;
      return true;
    }
    return bool(fail(error, std::string("unexpected '") + c + "' in the arguments"));
  }

  std::string_view s_;
  size_t i_ = 0;
};

using P = MethodParam;
constexpr P kSpeak[] = {{"text", ParamKind::Text, true}};
constexpr P kGesture[] = {{"name", ParamKind::Name, true}, {"prep", ParamKind::Number, false}, {"stroke", ParamKind::Number, false}};
constexpr P kTurnHead[] = {{"angle", ParamKind::Number, true}, {"attack", ParamKind::Number, false},
                           {"hold", ParamKind::Number, false}, {"decay", ParamKind::Number, false}};
constexpr P kNod[] = {{"amount", ParamKind::Number, false}, {"repetition", ParamKind::Number, false}};
constexpr P kTarget[] = {{"target", ParamKind::Name, true}};
constexpr P kExpression[] = {{"name", ParamKind::Name, true}, {"amount", ParamKind::Number, false}, {"duration", ParamKind::Number, false}};
constexpr P kEmotion[] = {{"name", ParamKind::Name, true}, {"amount", ParamKind::Number, false}};
constexpr P kWait[] = {{"duration", ParamKind::Number, true}};

constexpr MethodSpec kMethods[] = {
    {"speak", true, BehaviorType::Speech, "", kSpeak, "speech of the string"},
    {"write", false, BehaviorType::Speech, "", kSpeak, "text chat, not speech: not supported (warning)"},
    {"gesture", true, BehaviorType::Gesture, "", kGesture, "lexeme = name upper case; strokeStart = start + prep, strokeEnd = strokeStart + stroke (seconds)"},
    {"turnHead", true, BehaviorType::Head, "", kTurnHead, "TURN_LEFT (angle > 0) / TURN_RIGHT (< 0), |angle| degrees; ready = start + attack, relax = ready + hold, end = relax + decay"},
    {"nod", true, BehaviorType::Head, "NOD", kNod, "head NOD; amount 0..1, repetition"},
    {"shake", true, BehaviorType::Head, "SHAKE", kNod, "head SHAKE; amount 0..1, repetition"},
    {"look", true, BehaviorType::Gaze, "", kTarget, "gaze at a named target"},
    {"gaze", true, BehaviorType::Gaze, "", kTarget, "gaze at a named target"},
    {"point", true, BehaviorType::Pointing, "", kTarget, "point at a named target"},
    {"walk", true, BehaviorType::Locomotion, "", kTarget, "walk to a named target"},
    {"move", true, BehaviorType::Locomotion, "", kTarget, "walk to a named target"},
    {"expression", true, BehaviorType::FaceLexeme, "", kExpression, "faceLexeme name upper case; amount (default 0.5); duration seconds"},
    {"emotion", true, BehaviorType::FaceShift, "", kEmotion, "faceShift name upper case (persists); amount (default 0.5)"},
    {"wait", true, BehaviorType::Wait, "", kWait, "wait for the given seconds"},
};

}  // namespace

std::optional<Call> parseCall(std::string_view text, std::string& out_error) {
  return CallParser(text).parse(out_error);
}

bool normaliseQuotes(std::string& text) {
  bool changed = false;
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    if (i + 2 < text.size() && static_cast<unsigned char>(text[i]) == 0xE2 &&
        ((static_cast<unsigned char>(text[i + 1]) == 0x80 &&
          (static_cast<unsigned char>(text[i + 2]) == 0x9C || static_cast<unsigned char>(text[i + 2]) == 0x9D)) ||
         (static_cast<unsigned char>(text[i + 1]) == 0x80 && static_cast<unsigned char>(text[i + 2]) == 0xB3))) {
      out += '"';
      i += 2;
      changed = true;
    } else {
      out += text[i];
    }
  }
  text = std::move(out);
  return changed;
}

std::span<const MethodSpec> mpml3dMethods() { return kMethods; }

const MethodSpec* findMpml3dMethod(std::string_view method) {
  for (const auto& m : kMethods)
    if (m.method == method) return &m;
  return nullptr;
}

}  // namespace anima::markup::detail
