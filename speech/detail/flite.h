// Private: the libflite calls behind FliteVoice. Only speech/*.cpp include this.
#pragma once

#include <mutex>
#include <string>
#include <vector>

namespace anima::speech::detail {

// Every libflite call (registration and synthesis) holds this lock: libflite keeps global state
// (its voice list, lazily built voices) and is not documented as thread-safe.
std::mutex& fliteMutex();

// One token to synthesize: the word as Flite's tokenizer would have split it.
struct FliteToken {
  std::string name, prepunctuation, punctuation;
  float duration_stretch = 1.0f;  // Flite's local_duration_stretch for this token
};

// One utterance's result, times in seconds from the start of its wave.
struct FliteUtterance {
  int sample_rate_hz = 0;
  std::vector<float> samples;
  std::vector<std::string> phone_names;
  std::vector<double> phone_ends_s;  // Flite's segment "end" features
  std::vector<double> token_starts_s;  // per token; NaN when the token gave no words
};

// Synthesizes tokens with voice index (into fliteVoiceNames()) and a mean-F0 factor.
// Caller holds fliteMutex(). Reseeds libc's rand() (clustergen noise) for determinism.
// False when Flite gave nothing.
bool synthesizeTokens(int voice, const std::vector<FliteToken>& tokens, double pitch_scale, FliteUtterance& out);

// The voice's mean F0 in hertz (int_f0_target_mean, or the clustergen model's f0_mean), what
// a pitch factor of 1 speaks at. Caller holds fliteMutex().
double baseF0Hz(int voice);

// Splits a whitespace-free word into Flite's prepunctuation, name and punctuation with the
// voice's text_prepunctuation / text_postpunctuation sets.
FliteToken splitToken(int voice, std::string_view word);

}  // namespace anima::speech::detail
