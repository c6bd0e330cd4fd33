// Voices per character: `--voice NAME` (every character) and `--voice ID=NAME` (one character),
// and distinct voices for the other characters in order of appearance.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "markup/ir.h"
#include "speech/flite_voice.h"

namespace anima::speech {

struct VoiceOptions {
  std::optional<FliteVoice> all;  // --voice NAME: the first character's voice (default kal16)
  std::vector<std::pair<std::string, FliteVoice>> per_character;  // --voice ID=NAME, in order
};

// Reads one --voice value ("slt" or "alice=slt") into options. Returns an error message
// ("unknown voice \"x\"; voices: kal16, kal, awb, rms, slt") or nullopt.
std::optional<std::string> parseVoiceOption(std::string_view value, VoiceOptions& options);

struct VoiceAssignment {
  std::string character;  // as Behavior::character / Block::character spell it ("" = unnamed)
  FliteVoice voice;
};

// One voice per character id (characters in order of appearance, duplicates ignored): the
// explicit ID=NAME ones as given; the others distinct voices in the order kal16 (or `all`
// first), slt, rms, awb, kal, skipping voices already taken, cycling when all are taken.
std::vector<VoiceAssignment> assignVoices(std::span<const std::string> characters, const VoiceOptions& options);

// Character ids of a document in order of appearance: each block's character, then each of its
// behaviours' own character when set.
std::vector<std::string> charactersInOrder(const markup::Document& document);

}  // namespace anima::speech
