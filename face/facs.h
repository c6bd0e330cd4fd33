// FACS action units onto ARKit channels (Ekman, Friesen & Hager 2002, "Facial Action Coding
// System: the manual"; pairings after shared/reference/vocabularies.md §5).
#pragma once

#include <cstdint>
#include <optional>
#include <span>

#include "face/channels.h"

namespace anima::face {

// One AU at an intensity: what faceFacs carries and what expressions are made of.
struct AuActivation {
  std::uint8_t au = 0;        // FACS number (1 = Inner Brow Raiser, 12 = Lip Corner Puller, ...)
  Side side = Side::Both;     // the face's own side; unilateral AUs ("R12") use Left or Right
  float intensity01 = 1.0f;   // ratio in [0,1]; intensityFromLetter() turns A..E into this
};

// One row of the AU table: AU `au` at full intensity moves `shape` by `weight01`.
struct AuShape {
  std::uint8_t au;
  Arkit shape;
  float weight01;
};

// The whole AU -> ARKit table, sorted by AU. Claimed AUs: 1 2 4 5 6 7 9 10 11 12 13 14 15 16 17 18
// 19 20 22 23 24 25 26 27 28 29 34 41 42 43 44 45 46 61 62 63 64. Head AUs 51-58 are not face
// channels (the realizer turns them into head rotation); addAu ignores them and returns false.
std::span<const AuShape> auTable();
// The rows of one AU; empty when the AU is not claimed.
std::span<const AuShape> auShapes(int au);
bool isClaimedAu(int au);
// AU 51..58: head movement codes, valid in markup but not rendered by face/.
constexpr bool isHeadAu(int au) { return au >= 51 && au <= 58; }

// Adds `a` scaled by weight01 (ratio in [0,1], the envelope times the behaviour's amount) to `out`.
// A Left/Right activation moves only that side's channels and half of a centre channel (one
// browInnerUp serves both brows). AU 46 (wink) is unilateral by definition: Both winks the left
// eye. Returns false, leaving `out` untouched, for an AU that is not claimed. Does not clamp.
bool addAu(const AuActivation& a, float weight01, FaceWeights& out);

// FACS intensity letters to ratios. The manual's five levels are ordinal and unequal (A trace,
// B slight, C marked or pronounced, D severe or extreme, E maximum; C spans the widest range, A and
// E the narrowest): A 0.15, B 0.35, C 0.6, D 0.8, E 1.0 sit inside those ranges. Case-insensitive;
// nullopt for any other character.
std::optional<float> intensityFromLetter(char letter);

}  // namespace anima::face
