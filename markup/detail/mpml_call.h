#pragma once
// Private to markup/: MPML3D `Action` calls, `entity.method(args)` (shared/reference/
// fml-vhml-mpml.md §5.3), and the method table that maps them to behaviours, kept as data so
// that `anima lexicon` lists it.
//
//   action ::= ws? target "." method ws? "(" ws? args? ws? ")" ws? ";"? ws?
//   arg    ::= NUMBER | STRING | IDENT          STRING: "..." with \" and \\ escapes

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "markup/behavior_types.h"

namespace anima::markup::detail {

enum class CallArgKind : uint8_t { Number, String, Ident };

struct CallArg {
  CallArgKind kind = CallArgKind::Number;
  std::string text;  // string contents (unescaped) or identifier or the number as written
  double number = 0.0;
};

struct Call {
  std::string target;
  std::string method;
  std::vector<CallArg> args;
};

// Parses one call. On a syntax error returns nullopt with a one-line reason in out_error.
// The text must already have XML entities decoded and typographic quotes replaced.
std::optional<Call> parseCall(std::string_view text, std::string& out_error);

// Replaces U+201C, U+201D and U+2033 with '"'. Returns true when something was replaced.
bool normaliseQuotes(std::string& text);

// What an argument must be: a number, a string, or a name (a string or an identifier).
enum class ParamKind : uint8_t { Number, Text, Name };

struct MethodParam {
  std::string_view name;
  ParamKind kind;
  bool required;
};

struct MethodSpec {
  std::string_view method;
  bool supported;           // false: recognised but not realised (write): warning, dropped
  BehaviorType type;
  std::string_view lexeme;  // fixed lexeme (NOD, SHAKE); empty = from the arguments or none
  std::span<const MethodParam> params;
  std::string_view notes;
};

// The table, in lexicon order.
std::span<const MethodSpec> mpml3dMethods();
const MethodSpec* findMpml3dMethod(std::string_view method);

}  // namespace anima::markup::detail
