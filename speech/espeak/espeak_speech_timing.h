// Optional backend: eSpeak NG (GPL-3.0-or-later) synthesizing speech behaviours in-process, with
// the same timing interface as Flite's. Built only with -DANIMA_ESPEAK=ON: a binary linked with it
// is covered by the GPL, so the default build never links it (docs/DESIGN.md, "Speech").
// Word starts come from SSML marks placed before every word, phones from eSpeak's phoneme
// events mapped to the ARPAbet names of face/visemes.h; prosody is handed to eSpeak as SSML
// (prosody rate/pitch/volume per word, break, emphasis). Not bit-for-bit deterministic:
// eSpeak's wave generator keeps filter state from one synthesis to the next (restarting it per
// synthesis hangs libespeak-ng 1.51), so a speech rendered after another differs a little in its
// samples, and by a few milliseconds in the silence trimmed and so in its times.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "speech/synthesized_speech_timing.h"

namespace anima::speech {

inline constexpr std::string_view kDefaultESpeakVoice = "en-us";

// True when eSpeak NG knows the voice name ("en-us", "en", "en-us+f3": a language with an
// optional variant) and the library can start (its data folder is installed).
bool eSpeakHasVoice(std::string_view name);

// One eSpeak voice speaking a behaviour (speech.text with speech.prosody, markers at its word
// starts) into out: 22,050 Hz samples from the first speech sound, word starts, ARPAbet phones
// contiguous from 0 to the end. Serialized process-wide (eSpeak keeps global state). An empty
// text or an unknown voice gives no samples, duration 0 and every marker at 0.
void renderESpeak(std::string_view voice, const markup::Behavior& speech, SpeechAudio& out);

class ESpeakSpeechTiming final : public SynthesizedSpeechTiming {
 public:
  explicit ESpeakSpeechTiming(std::string default_voice = std::string(kDefaultESpeakVoice));
  // The voice of character id (Behavior::character). Call before scheduling.
  void setVoice(std::string_view character, std::string voice);
  std::string_view voiceFor(const markup::Behavior& speech) const;

 private:
  std::string voiceKey(const markup::Behavior& speech) const override;
  void render(const markup::Behavior& speech, SpeechAudio& out) const override;

  std::string default_voice_;
  std::map<std::string, std::string, std::less<>> voices_;
};

}  // namespace anima::speech
