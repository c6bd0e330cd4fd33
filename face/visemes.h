// Speech to timed visemes: from text (letter-to-sound, letter_to_sound.h) spread over word times,
// or from a TTS engine's timed phones. Phone classes follow vocabularies.md §4.1 (ARPAbet ->
// Oculus 15); relative phone durations follow TalkingHead's lipsync-en (realization.md §1d).
#pragma once

#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "face/channels.h"

namespace anima::face {

// One viseme target over [start_s, end_s) (absolute seconds), peaking at its middle.
struct VisemeKey {
  double start_s = 0.0;
  double end_s = 0.0;
  Viseme viseme = Viseme::sil;
  float weight01 = 1.0f;  // target strength; < 1 for /hh/, which only shapes the coming vowel
};

// A phone from a TTS engine (Flite names: lower-case ARPAbet, "pau" for silence).
struct TimedPhone {
  double start_s = 0.0;
  double end_s = 0.0;
  std::string_view phone;
};

// Oculus viseme of one ARPAbet phone (case-insensitive; a trailing stress digit "ah0" is
// ignored): pau, sil, h#, brth -> sil. Diphthongs give their first viseme (see visemesFromPhones).
// hh gives nullopt: it has no shape of its own. Unknown names give nullopt as well.
std::optional<Viseme> visemeOfPhone(std::string_view phone);

// Text spoken from word_starts_s[i] (absolute seconds, one per whitespace-separated word) to the
// next word's start, the last word to end_s. Each word's phones share its span in proportion to
// their relative durations; a word ending in , ; : . ! ? keeps 3 duration units of silence at its
// end (TalkingHead's comma). Missing starts (fewer starts than words) are spread evenly between
// the last given start (or 0) and end_s; extra starts are ignored; starts that go backwards are
// raised to the previous one. Appends keys, sorted and not overlapping, to `out` (not cleared).
void visemesFromText(std::string_view text, std::span<const double> word_starts_s, double end_s,
                     std::vector<VisemeKey>& out);

// Timed phones to keys: one key per phone; a diphthong (aw ay ey ow oy) splits in two halves
// (ay -> aa then ih); hh copies the next phone's viseme at weight 0.5; unknown phones become sil.
// Appends to `out` (not cleared).
void visemesFromPhones(std::span<const TimedPhone> phones, std::vector<VisemeKey>& out);

// The precondition of VisemeJob: start_s <= end_s for every key, starts and ends non-decreasing.
bool validVisemeKeys(std::span<const VisemeKey> keys);

}  // namespace anima::face
