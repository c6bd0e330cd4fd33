#include "speech/flite_speech_timing.h"

#include <algorithm>
#include <cmath>

#include <cstdio>

namespace anima::speech {

FliteSpeechTiming::FliteSpeechTiming(FliteVoice default_voice) : default_voice_(default_voice) {}

void FliteSpeechTiming::setVoice(std::string_view character, FliteVoice voice) {
  voices_.insert_or_assign(std::string(character), voice);
}

FliteVoice FliteSpeechTiming::voiceFor(const markup::Behavior& speech) const {
  if (auto it = voices_.find(speech.character); it != voices_.end()) return it->second;
  return default_voice_;
}

std::string FliteSpeechTiming::cacheKey(const FliteVoice& voice, const markup::Behavior& speech) {
  std::string key(voice.name());
  key += '\x1f';
  key += speech.text;
  for (const markup::ProsodySpan& p : speech.prosody) {
    char numbers[64];
    std::snprintf(numbers, sizeof numbers, "\x1f%u:%u:%.17g:", p.first_word, p.end_word, p.scale);
    key += numbers;
    key += p.kind;
    key += '=';
    key += p.value;
  }
  // marker_s depends on the markers' word indices (the samples do not; a few bytes more).
  for (const markup::SpeechMarker& m : speech.markers) key += "\x1e" + std::to_string(m.word_index);
  return key;
}

std::shared_ptr<const SpeechAudio> FliteSpeechTiming::audio(const markup::Behavior& speech) const {
  const FliteVoice voice = voiceFor(speech);
  std::string key = cacheKey(voice, speech);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = cache_.find(key); it != cache_.end()) return it->second;
  }
  // Synthesized without the cache's lock: other speeches' cache hits need not wait.
  auto rendered = std::make_shared<const SpeechAudio>(voice.render(speech));
  std::lock_guard<std::mutex> lock(mutex_);
  ++syntheses_;
  auto [it, inserted] = cache_.emplace(std::move(key), std::move(rendered));
  return it->second;
}

void FliteSpeechTiming::time(const markup::Behavior& speech, scheduler::SpeechTimes& out) const {
  const std::shared_ptr<const SpeechAudio> a = audio(speech);
  // As the text model does: an explicit marker time (`<tm time>`, USC/ICT `<sync time>`) is an
  // anchor the markup gives; the speech after it keeps its own length.
  double end = a->duration_s;
  out.marker_s.clear();
  for (const markup::SpeechMarker& m : speech.markers) {
    const double spoken = m.word_index < a->word_starts_s.size() ? a->word_starts_s[m.word_index] : a->duration_s;
    if (std::isfinite(m.time_s)) {
      out.marker_s.push_back(m.time_s);
      end = std::max(end, m.time_s + (a->duration_s - spoken));
    } else {
      out.marker_s.push_back(spoken);
    }
  }
  out.duration_s = end;
}

size_t FliteSpeechTiming::syntheses() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return syntheses_;
}

void FliteSpeechTiming::clearCache() {
  std::lock_guard<std::mutex> lock(mutex_);
  cache_.clear();
}

}  // namespace anima::speech
