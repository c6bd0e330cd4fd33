// Named facial expressions as FACS AU sets: the 17 BML 1.0 faceLexeme values (and their
// LEFT/RIGHT eye extensions), the emotion names the FML, VHML and MPML readers emit as lexemes,
// and a repertoire of conversational, cognitive, affective and physical displays from the FACS
// literature (sources per entry in expressions.cpp).
#pragma once

#include <span>
#include <string_view>

#include "face/facs.h"

namespace anima::face {

struct Expression {
  std::string_view name;         // upper case, as markup lexemes are ("RAISE_BROWS", "JOY")
  std::string_view category;     // "bml", "bml-ext", "emotion", "conversational", "cognitive", "affective", "physical"
  std::string_view description;  // one line for `anima lexicon`, with the source of the AU set
  std::span<const AuActivation> aus;  // empty only for NEUTRAL (no action)
};

// The expression called `name`, or nullptr. Names compare case-insensitively and treat '-', ' '
// and '_' alike, so MPML's "happy-for" and VHML's upper-cased element names find their entry.
// Static storage: the pointer stays valid for the program's life. Not for per-frame use (a scan).
const Expression* findExpression(std::string_view name);

// Every entry, in a stable order (BML first), for `anima lexicon`.
std::span<const Expression> expressions();

}  // namespace anima::face
