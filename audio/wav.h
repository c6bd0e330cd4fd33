// RIFF WAVE files: reading PCM (8/16/24/32-bit) and IEEE float (32/64-bit), mono or any channel
// count, WAVE_FORMAT_EXTENSIBLE included; writing 16-bit PCM. Microsoft's "Multimedia
// Programming Interface and Data Specifications 1.0" (1991) and the WAVE_FORMAT_EXTENSIBLE note.
#pragma once

#include <filesystem>
#include <optional>
#include <span>

#include "audio/audio_buffer.h"

namespace anima::audio {

struct WavReadResult {
  AudioBuffer audio;                 // valid when ok()
  std::optional<AudioError> error;   // set when the file could not be read
  // A data chunk that claimed more bytes than the file has is read up to the end of the file:
  // the audio is kept and truncated is set (a warning is due, not an error).
  bool truncated = false;
  bool ok() const { return !error.has_value(); }
};

// Reads the whole file. Never throws; malformed input gives an error with a code.
WavReadResult readWav(const std::filesystem::path& path);
// The same from bytes already in memory (the file's whole content).
WavReadResult parseWav(std::span<const unsigned char> bytes);

// 16-bit PCM, audio.channels channels (1 or more) at audio.sample_rate_hz; samples clipped to
// [-1, 1] and rounded to the nearest step of 1/32767. Returns nullopt on success.
std::optional<AudioError> writeWav(const std::filesystem::path& path, const AudioBuffer& audio);
// The file's bytes, as writeWav writes them.
std::vector<unsigned char> encodeWav16(const AudioBuffer& audio);

}  // namespace anima::audio
