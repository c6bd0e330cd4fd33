// Flite (CMU, BSD-like licence: speech/NOTICE) synthesizing speech behaviours in-process: the
// samples and, from Flite's segment relation, word starts, marker times and phones. Flite's
// leading and trailing pauses are trimmed from the timing and the audio alike, so sample 0 is
// the first speech sound. Deterministic: the same behaviour and voice give the same samples.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "markup/ir.h"
#include "speech/speech_audio.h"

namespace anima::speech {

// The voices libflite1 ships on Debian 12, by short name: "kal" (diphone, 8 kHz), "kal16"
// (diphone, 16 kHz), "awb", "rms", "slt" (clustergen, 16 kHz). The first is the default.
std::span<const std::string_view> fliteVoiceNames();
inline constexpr std::string_view kDefaultFliteVoice = "kal16";

class FliteVoice {
 public:
  // The voice called name: a short name of fliteVoiceNames() or its Flite name ("cmu_us_slt"),
  // case-insensitive. nullopt for any other name.
  static std::optional<FliteVoice> open(std::string_view name);
  // The default voice (kDefaultFliteVoice).
  FliteVoice();

  std::string_view name() const;  // the short name
  int sampleRate() const;         // Hz of the samples render() returns (8000 or 16000)

  // Synthesizes speech.text with speech.prosody applied:
  // - rate (scale r): the words of the span last 1/r as long (Flite's local_duration_stretch);
  // - pitch (scale p): the span's mean F0 times p (int_f0_target_mean, or f0_shift for
  //   clustergen voices); the speech is synthesized in runs of equal pitch; a value in hertz
  //   ("120Hz", "+10Hz") is taken against the voice's own mean F0 instead of the scale;
  // - volume (scale v): the span's samples times v (a 5 ms ramp at each edge);
  // - emphasis (none|reduced|moderate|strong): strong 1.2x longer and 1.4x louder, moderate
  //   1.1x and 1.2x, reduced 0.95x and 0.8x;
  // - break (value: seconds, "0.5", as the readers write it): a pause of that length before the
  //   span's first word, or at the end when first_word is the number of words (the speech is cut
  //   into utterances there: at a phrase boundary the break replaces Flite's own pause);
  // other kinds (say-as, voice, phoneme, emotion, range, ...) change nothing.
  // Thread-safe: calls into libflite are serialized process-wide (each synthesis reseeds libc's
  // rand(), which the clustergen voices use for noise). Never throws; an empty text
  // gives no samples, duration 0 and every marker at 0.
  void render(const markup::Behavior& speech, SpeechAudio& out) const;
  SpeechAudio render(const markup::Behavior& speech) const {
    SpeechAudio out;
    render(speech, out);
    return out;
  }
  // The same for plain text with no prosody and no markers.
  SpeechAudio renderText(std::string_view text) const;

 private:
  explicit FliteVoice(int index) : index_(index) {}
  int index_ = 0;  // into fliteVoiceNames()
};

}  // namespace anima::speech
