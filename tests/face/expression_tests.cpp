// The expression table: coverage of BML, of the readers' emotion lexemes, and of the repertoire.
#include <doctest/doctest.h>

#include <numeric>
#include <string>

#include "face/expressions.h"

using namespace anima::face;

TEST_SUITE("face") {

TEST_CASE("everyBml10FaceLexemeHasAnExpression") {
  for (const char* name : {"OBLIQUE_BROWS", "RAISE_BROWS", "RAISE_LEFT_BROW", "RAISE_RIGHT_BROW", "LOWER_BROWS",
                           "LOWER_LEFT_BROW", "LOWER_RIGHT_BROW", "LOWER_MOUTH_CORNERS", "LOWER_LEFT_MOUTH_CORNER",
                           "LOWER_RIGHT_MOUTH_CORNER", "RAISE_MOUTH_CORNERS", "RAISE_RIGHT_MOUTH_CORNER",
                           "RAISE_LEFT_MOUTH_CORNER", "OPEN_MOUTH", "OPEN_LIPS", "WIDEN_EYES", "CLOSE_EYES"}) {
    CAPTURE(name);
    const Expression* e = findExpression(name);
    REQUIRE(e);
    CHECK(e->category == "bml");
  }
}

TEST_CASE("everyEmotionLexemeTheReadersEmitHasAnExpression") {
  // FML expr types, VHML EML element names upper-cased, MPML expression/emotion names (OCC).
  for (const char* name :
       {"JOY", "HAPPY", "HAPPINESS", "ANGER", "ANGRY", "SAD", "SADNESS", "FEAR", "AFRAID", "SURPRISE", "SURPRISED",
        "DISGUST", "DISGUSTED", "CONTEMPT", "NEUTRAL", "SMILE", "CONFUSED", "DAZED", "DISTRESS", "HAPPY-FOR",
        "GLOATING", "RESENTMENT", "SORRY-FOR", "HOPE", "SATISFACTION", "RELIEF", "FEARS-CONFIRMED",
        "DISAPPOINTMENT", "PRIDE", "ADMIRATION", "SHAME", "REPROACH", "LIKING", "DISLIKING", "GRATITUDE",
        "GRATIFICATION", "REMORSE", "LOVE", "HATE"}) {
    CAPTURE(name);
    CHECK(findExpression(name) != nullptr);
  }
}

TEST_CASE("everyExpressionButNeutralHasClaimedAusThatMoveTheFace") {
  for (const Expression& e : expressions()) {
    CAPTURE(std::string(e.name));
    CHECK_FALSE(e.description.empty());
    if (e.name == "NEUTRAL") {
      CHECK(e.aus.empty());
      continue;
    }
    REQUIRE_FALSE(e.aus.empty());
    FaceWeights w;
    for (const AuActivation& a : e.aus) {
      CHECK(isClaimedAu(a.au));
      CHECK(a.intensity01 > 0.0f);
      CHECK(addAu(a, 1.0f, w));
    }
    CHECK(std::accumulate(w.arkit.begin(), w.arkit.end(), 0.0f) > 0.1f);
  }
}

TEST_CASE("theRepertoireHasAtLeastThirtyDisplaysBeyondTheBasicEmotions") {
  int n = 0;
  for (const Expression& e : expressions())
    if (e.category == "conversational" || e.category == "cognitive" || e.category == "physical" ||
        e.category == "affective")
      ++n;
  CHECK(n >= 30);
  for (const char* name : {"THINKING", "DOUBT", "AGREEMENT", "INTEREST", "CONFUSION", "CONCENTRATION", "PAIN",
                           "TIREDNESS"})
    CHECK(findExpression(name) != nullptr);
}

TEST_CASE("expressionLookupIgnoresCaseAndTreatsHyphensAsUnderscores") {
  CHECK(findExpression("raise_brows") == findExpression("RAISE_BROWS"));
  CHECK(findExpression("happy-for") == findExpression("HAPPY_FOR"));
  CHECK(findExpression("Fears Confirmed") == findExpression("FEARS_CONFIRMED"));
  CHECK(findExpression("NOT_AN_EXPRESSION") == nullptr);
  CHECK(findExpression("") == nullptr);
}

}  // TEST_SUITE
