#pragma once
// BML 1.0 sync references (bml-1.0.md §6; OpenBMLParser SyncRef.java / SyncRefTest.java):
//
//   syncref  ::= offset
//              | [ blockId ":" ] behId ":" syncId [ sign offset ]
//              | [ blockId ":" ] behId ":" "stroke" ":" iteration [ sign offset ]
//
// White space is allowed around ':' and the sign. Ids may contain '-', '+' and spaces, so a
// trailing `sign number` is taken from the right of the last ':' only when the number parses.
// A '-' between an id character and a letter or '_' is part of the sync id (`say-it:mark-x`,
// `beat1:custom-sync1`); any other sign after the last ':' that is not followed by a number makes
// the reference invalid (`beh2:end+x`, `beh2:mark-1x`, and, deliberately unlike the reference
// parser, `beh2:end+`).
// `bml:start+t` is the block start, the same as the bare offset `t`.

#include <string>
#include <string_view>

#include "markup/ir.h"

namespace anima::markup {

// Offsets beyond this many seconds (about 11.6 days) are "out of range" (DESIGN.md).
inline constexpr double kMaxSyncOffset_s = 1.0e6;

// Parses `text` into out (pos is left untouched). Returns false with a one-line reason in
// out_error when the text is not a valid reference; out is then unspecified.
bool parseSyncRef(std::string_view text, SyncRef& out, std::string& out_error);

// Same point in time: equal block, behaviour, sync id, iteration and offset (positions ignored).
bool sameReference(const SyncRef& a, const SyncRef& b);

// Canonical text: "0.1" for a block offset, else "[block:]beh:sync[:n][+o|-o]".
std::string formatSyncRef(const SyncRef& ref);

// A head's plan has at most this many cycles of its stroke, whatever its repetition=.
inline constexpr int kMaxStrokeCycles = 1000;

// Cycles of b's stroke in its plan: a head's repetition rounded up (a fraction plans the cycle it
// ends in), from 1 to kMaxStrokeCycles; 1 for every other behaviour. Each cycle past the first
// is a sync point a reference can name, stroke:1 to stroke:n-1. The reader resolves references
// by it and the scheduler lays out its keys by it, so that the two agree.
int strokeCycles(const Behavior& b);

}  // namespace anima::markup
