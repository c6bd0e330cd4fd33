#pragma once
// Private to markup/: the VHML reader's intermediate form (vhml_reader.cpp) and its resolution
// into the IR (vhml_resolve.cpp). While reading, positions are Anchors (speech part, word index,
// offset); once every part's words are known they become SyncRefs: word 0 is the part's start,
// the word count its end, anything between a generated marker "w<index>"; an empty part (no
// words, so no speech) resolves to where it starts.

#include <set>
#include <string>
#include <utility>
#include <vector>

#include "markup/ir.h"

namespace anima::markup::detail {

inline constexpr double kNoTime = -1.0;

struct Anchor {
  int part = -1;  // -1: the block start
  uint32_t word = 0;
  double offset_s = 0.0;
  std::string mark;  // a user marker at that word that names the point
};

struct Part {
  Anchor start;
  std::string text;
  uint32_t count = 0;
  std::vector<SpeechMarker> marks;
  std::vector<ProsodySpan> prosody;
  std::set<uint32_t> generated;
  SourcePos pos;
  std::string character;
  std::vector<Param> voice;
  std::string id;
};

struct Pending {
  Behavior b;
  Anchor start;
  std::string start_after;  // bind start to this behaviour's end instead (back to back)
  bool has_end = false;
  Anchor end;
  double duration_s = kNoTime;
  bool has_cap = false;
  Anchor cap;  // end <= cap
};

struct Slot {
  bool is_part = false;
  int index = -1;  // -1: reserved and never filled
};

// Everything the reader collected; `slots` keeps document order for the block's behaviours.
struct VhmlParts {
  std::vector<Part> parts;
  std::vector<Pending> pending;
  std::vector<Slot> slots;
  std::vector<std::pair<std::string, std::string>> channel_pairs;  // (earlier, later) on one channel
};

// Appends the speeches (one per part with words), the behaviours and their constraints to
// block, resolving every anchor. Returns the user marks that fell outside any speech.
std::vector<SpeechMarker> buildVhmlBlock(VhmlParts& parts, Block& block);

}  // namespace anima::markup::detail
