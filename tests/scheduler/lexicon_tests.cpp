// Lexicon lookups (scheduler/lexicon.h) against the definition read off the entry list: a type
// that needs a lexeme finds the entry of its type with that lexeme; any other type finds the
// last entry of its type without one, whatever lexeme the markup gave.
#include <doctest/doctest.h>

#include <string_view>

#include "scheduler/lexicon.h"

using namespace anima;

TEST_SUITE("scheduler") {

TEST_CASE("lexiconFindsEachTypesOwnEntry") {
  const auto entries = scheduler::lexiconEntries();
  for (int t = 0; t < markup::kBehaviorTypeCount; ++t) {
    const auto type = static_cast<markup::BehaviorType>(t);
    CAPTURE(t);
    for (std::string_view lexeme : {"", "NOD", "BEAT", "RAISE_BROWS", "NO_SUCH_LEXEME"}) {
      CAPTURE(lexeme);
      const scheduler::LexiconEntry* expected = nullptr;
      for (const auto& e : entries) {
        if (e.type != type) continue;
        if (scheduler::typeNeedsLexeme(type) ? !expected && e.lexeme == lexeme : e.lexeme.empty()) expected = &e;
      }
      CHECK(scheduler::findLexiconEntry(type, lexeme) == expected);
    }
  }
  const auto* gaze = scheduler::findLexiconEntry(markup::BehaviorType::Gaze, "ANY");
  REQUIRE(gaze != nullptr);
  CHECK(gaze->type == markup::BehaviorType::Gaze);
  CHECK(gaze->phase_count == 3);
}

}  // TEST_SUITE
