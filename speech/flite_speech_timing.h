// The scheduler's speech timing from Flite: the duration and marker times of the audio the
// realizer will play. Renderings are cached, so the scheduler's repeated asks and the realizer's
// later audio request synthesize each speech once.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <unordered_map>

#include "scheduler/speech_timing.h"
#include "speech/flite_voice.h"

namespace anima::speech {

class FliteSpeechTiming final : public scheduler::SpeechTiming {
 public:
  // default_voice speaks for every character without a voice of its own.
  explicit FliteSpeechTiming(FliteVoice default_voice = FliteVoice());

  // The voice of character id (Behavior::character). Call before scheduling; not synchronized
  // with time()/audio() running on other threads.
  void setVoice(std::string_view character, FliteVoice voice);
  // The voice a behaviour is spoken with: its character's, else the default.
  FliteVoice voiceFor(const markup::Behavior& speech) const;

  using scheduler::SpeechTiming::time;
  // duration_s and one marker time per Behavior::markers entry, from the Flite rendering
  // (SpeechAudio::duration_s and marker_s). Explicit marker times (`<tm time>`) belong to
  // prerecorded audio and are not used here: the timing is the synthesized audio's.
  void time(const markup::Behavior& speech, scheduler::SpeechTimes& out) const override;

  // The rendering of a speech (synthesized on the first ask, then shared). Never null.
  std::shared_ptr<const SpeechAudio> audio(const markup::Behavior& speech) const;

  // Renderings synthesized so far (cache misses), for tests and statistics.
  size_t syntheses() const;
  void clearCache();

  // Thread-safety: time() and audio() may be called from several threads at once (a mutex guards
  // the cache; synthesis itself is serialized in libflite's lock). A speech asked for by two
  // threads at once may be synthesized twice; both get equal renderings.

 private:
  // Voice + text + prosody (what the samples depend on) + marker word indices (marker_s).
  static std::string cacheKey(const FliteVoice& voice, const markup::Behavior& speech);

  FliteVoice default_voice_;
  std::map<std::string, FliteVoice, std::less<>> voices_;
  mutable std::mutex mutex_;
  mutable std::unordered_map<std::string, std::shared_ptr<const SpeechAudio>> cache_;
  mutable size_t syntheses_ = 0;
};

}  // namespace anima::speech
