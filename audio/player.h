// Live playback through the default OpenAL output device. On a machine without one (a server,
// CI) the player says so once and every play is a clean no-op.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "audio/audio_buffer.h"

namespace anima::audio {

class LivePlayer {
 public:
  // Opens the default output device; never throws. available() says whether it worked.
  LivePlayer();
  ~LivePlayer();
  LivePlayer(const LivePlayer&) = delete;
  LivePlayer& operator=(const LivePlayer&) = delete;

  bool available() const { return device_ != nullptr; }
  // The device's name when available, else why there is none.
  const std::string& status() const { return status_; }
  // The "no output device" message the first time it is asked for, nullopt afterwards and when
  // a device exists: the caller prints it once.
  std::optional<std::string> takeWarning();

  // Plays mono or stereo audio from its start, waiting until it ends when wait is true; without
  // waiting, the sound plays on and its buffer is freed by a later play or the destructor.
  // False (nothing played) without a device or when OpenAL refuses the buffer.
  bool play(const AudioBuffer& audio, bool wait = true);

 private:
  void* device_ = nullptr;   // ALCdevice*: OpenAL types stay out of this header
  void* context_ = nullptr;  // ALCcontext*
  std::string status_;
  bool warned_ = false;
  std::vector<unsigned> sources_, buffers_;  // ALuint: sounds started without waiting
};

// One-shot helper: plays audio on the default device and waits. Without a device, returns false
// and sets *out_warning (when given) the first time in this process only.
bool playLive(const AudioBuffer& audio, std::string* out_warning = nullptr);

}  // namespace anima::audio
