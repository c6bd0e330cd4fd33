// Several mono speeches placed on the realizer clock and mixed into one buffer whose frame 0 is
// clock 0. Rendered through OpenAL Soft's loopback device (ALC_SOFT_loopback), so that a file is
// rendered headless by the same mixer that plays live; without the extension, a plain software
// mix with a warning.
#pragma once

#include <span>
#include <string>

#include "audio/audio_buffer.h"

namespace anima::audio {

// One speech to place: mono samples at their own rate, resampled to the output rate.
struct MixInput {
  std::span<const float> samples;  // mono, borrowed for the duration of the call
  int sample_rate_hz = 16000;
  double start_s = 0.0;            // realizer clock; a part before 0 is cut off
  float gain = 1.0f;               // linear amplitude factor (>= 0)
};

enum class MixBackend : unsigned char {
  OpenAlLoopback,  // OpenAL Soft rendered the mix (ALC_SOFT_loopback)
  Software,        // the plain software mix
};

struct MixOptions {
  int sample_rate_hz = 22050;      // output rate (>= 8000)
  int channels = 1;                // 1 (mono) or 2 (stereo: the same signal on both channels)
  double min_duration_s = 0.0;     // the output lasts at least this long (e.g. the animation)
  bool use_openal = true;          // false: the software mix without a warning
};

struct MixResult {
  AudioBuffer audio;               // options.channels interleaved at options.sample_rate_hz
  MixBackend backend = MixBackend::Software;
  std::string warning;             // non-empty when OpenAL was asked for and not available
};

// Output length: the latest end of an input (or min_duration_s). Input i covers frames
// [round(start_s * rate), ... + its resampled length). Sums are not limited: a sum beyond
// [-1, 1] stays in the buffer and is clipped when written as PCM. Never throws.
MixResult mixSpeeches(std::span<const MixInput> inputs, const MixOptions& options);

// The software mix alone (the reference the loopback rendering is tested against).
AudioBuffer mixSoftware(std::span<const MixInput> inputs, const MixOptions& options);

}  // namespace anima::audio
