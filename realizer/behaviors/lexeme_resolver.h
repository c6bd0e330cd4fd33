#pragma once
// Lexemes that real generators write but the lexicon does not list (Greta's GREET_GES_R,
// DEICTIC_YOU, DOWN_ASIDE_LEFT; MPML's Microsoft Agent acts Greet, Explain, GestureLeft; a user's
// own gestures from --lexicon) are mapped before scheduling to the closest realization: by an
// alias table, by their parts (a hand suffix, a known lexeme inside the name, head directions),
// with one warning that says what was used. What nothing fits is left alone, and the scheduler
// drops it with CANNOT_CREATE_BEHAVIOR as before.
//
// A gesture realized from a form other than its lexeme keeps the form's name in the parameter
// "form"; its lexeme becomes the lexicon entry whose phase durations it borrows.

#include "markup/diagnostics.h"
#include "markup/ir.h"
#include "realizer/behaviors/gesture_lexicon.h"

namespace anima::realizer {

class LexemeResolver {
 public:
  explicit LexemeResolver(const GestureLexicon& lexicon) : lexicon_(lexicon) {}

  // Rewrites the gesture and head behaviours of every block of `document` in place; warnings
  // (CANNOT_CREATE_BEHAVIOR, reaching BML clients) go to `diagnostics`.
  void apply(markup::Document& document, markup::Diagnostics& diagnostics) const;

 private:
  const GestureLexicon& lexicon_;
};

// The head lexeme a generator's name stands for, by its parts ("" when none fits).
std::string_view headLexemeByParts(std::string_view upper_name);

}  // namespace anima::realizer
