#include "speech/prerecorded_timing.h"

namespace anima::speech {

std::shared_ptr<const PrerecordedSpeech> PrerecordedSpeechTiming::recording(const markup::Behavior& speech) const {
  if (speech.audio_path.empty()) return nullptr;
  const std::string key = speech.audio_path + '\x1f' + speech.text;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = cache_.find(key); it != cache_.end()) return it->second;
  }
  PrerecordedResult r = loadPrerecorded(speech.audio_path, speech, voice_);
  std::shared_ptr<const PrerecordedSpeech> loaded;
  if (r.speech) loaded = std::make_shared<const PrerecordedSpeech>(std::move(*r.speech));
  std::lock_guard<std::mutex> lock(mutex_);
  return cache_.emplace(key, std::move(loaded)).first->second;
}

void PrerecordedSpeechTiming::time(const markup::Behavior& speech, scheduler::SpeechTimes& out) const {
  const auto rec = recording(speech);
  if (!rec) {
    fallback_->time(speech, out);
    return;
  }
  out.duration_s = rec->audio.duration_s;
  out.marker_s = rec->audio.marker_s;
}

}  // namespace anima::speech
