// Sampled audio as the audio module passes it around: interleaved float frames.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace anima::audio {

// Interleaved frames (channel 0 of frame i at samples[i * channels]), each sample nominally in
// [-1, 1]; values outside are kept and clipped only when written as PCM.
struct AudioBuffer {
  int sample_rate_hz = 0;
  int channels = 1;
  std::vector<float> samples;

  size_t frames() const { return channels > 0 ? samples.size() / static_cast<size_t>(channels) : 0; }
  double duration_s() const { return sample_rate_hz > 0 ? static_cast<double>(frames()) / sample_rate_hz : 0.0; }
};

// Stable codes for audio input and output problems; messages say what and where.
enum class AudioErrorCode : unsigned char {
  CannotOpen,         // the file cannot be opened or read
  NotWav,             // no RIFF/WAVE header (or RF64, which is not read)
  MissingChunk,       // no fmt or no data chunk
  UnsupportedFormat,  // a sample format other than PCM 8/16/24/32-bit or IEEE float 32/64-bit
  Truncated,          // a chunk runs past the end of the file
  WriteFailed,        // the output file cannot be written
  InvalidArgument,    // a caller's buffer the operation cannot take (no channels, rate 0)
};

// "AUDIO_NOT_WAV", ... : stable upper-case names for diagnostics.
std::string_view audioErrorCodeName(AudioErrorCode code);

struct AudioError {
  AudioErrorCode code = AudioErrorCode::CannotOpen;
  std::string message;
};

}  // namespace anima::audio
