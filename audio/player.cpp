// Live playback: one OpenAL device and context per player, a static buffer per play.
#include "audio/player.h"

#include <AL/al.h>
#include <AL/alc.h>
#include <AL/alext.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <unistd.h>
#include <cstdio>

namespace anima::audio {

namespace {

// OpenAL Soft probes its backends (ALSA among them), and libasound prints its own errors on
// stderr when a machine has no sound card. The one line the caller prints says it better, so the
// probe runs with stderr pointed at /dev/null.
ALCdevice* openDefaultDeviceQuietly() {
  std::fflush(stderr);
  const int saved = dup(STDERR_FILENO);
  const int null = open("/dev/null", O_WRONLY);
  if (saved >= 0 && null >= 0) dup2(null, STDERR_FILENO);
  ALCdevice* device = alcOpenDevice(nullptr);
  std::fflush(stderr);
  if (saved >= 0) {
    dup2(saved, STDERR_FILENO);
    close(saved);
  }
  if (null >= 0) close(null);
  return device;
}

}  // namespace

LivePlayer::LivePlayer() {
  ALCdevice* device = openDefaultDeviceQuietly();
  if (!device) {
    status_ = "no audio output device (OpenAL could not open the default device); live playback is off";
    return;
  }
  ALCcontext* context = alcCreateContext(device, nullptr);
  if (!context) {
    alcCloseDevice(device);
    status_ = "the audio output device refused a context; live playback is off";
    return;
  }
  device_ = device;
  context_ = context;
  const ALCchar* name = alcGetString(device, ALC_DEVICE_SPECIFIER);
  status_ = name ? name : "default output device";
}

namespace {
// Frees the sounds that have stopped (all of them when all is true).
void reap(std::vector<unsigned>& sources, std::vector<unsigned>& buffers, bool all) {
  for (size_t i = sources.size(); i-- > 0;) {
    ALint state = AL_STOPPED;
    if (!all) alGetSourcei(sources[i], AL_SOURCE_STATE, &state);
    if (state == AL_PLAYING || state == AL_INITIAL) continue;
    alSourceStop(sources[i]);
    alDeleteSources(1, &sources[i]);
    alDeleteBuffers(1, &buffers[i]);
    sources.erase(sources.begin() + static_cast<std::ptrdiff_t>(i));
    buffers.erase(buffers.begin() + static_cast<std::ptrdiff_t>(i));
  }
}
}  // namespace

LivePlayer::~LivePlayer() {
  if (!device_) return;
  auto* context = static_cast<ALCcontext*>(context_);
  if (alcMakeContextCurrent(context) == ALC_TRUE) reap(sources_, buffers_, true);
  if (alcGetCurrentContext() == context) alcMakeContextCurrent(nullptr);
  alcDestroyContext(context);
  alcCloseDevice(static_cast<ALCdevice*>(device_));
}

std::optional<std::string> LivePlayer::takeWarning() {
  if (available() || warned_) return std::nullopt;
  warned_ = true;
  return status_;
}

bool LivePlayer::play(const AudioBuffer& audio, bool wait) {
  if (!device_ || audio.sample_rate_hz <= 0 || (audio.channels != 1 && audio.channels != 2)) return false;
  if (alcMakeContextCurrent(static_cast<ALCcontext*>(context_)) != ALC_TRUE) return false;
  reap(sources_, buffers_, false);
  std::vector<int16_t> pcm(audio.samples.size());
  for (size_t i = 0; i < pcm.size(); ++i) {
    const float s = std::isfinite(audio.samples[i]) ? std::clamp(audio.samples[i], -1.0f, 1.0f) : 0.0f;
    pcm[i] = static_cast<int16_t>(std::lrint(s * 32767.0f));
  }
  alGetError();
  ALuint buffer = 0, source = 0;
  alGenBuffers(1, &buffer);
  alGenSources(1, &source);
  alBufferData(buffer, audio.channels == 2 ? AL_FORMAT_STEREO16 : AL_FORMAT_MONO16, pcm.data(),
               static_cast<ALsizei>(pcm.size() * sizeof(int16_t)), audio.sample_rate_hz);
  alSourcei(source, AL_SOURCE_RELATIVE, AL_TRUE);
  alSourcei(source, AL_BUFFER, static_cast<ALint>(buffer));
  alSourcePlay(source);
  bool ok = alGetError() == AL_NO_ERROR;
  if (ok && wait) {
    ALint state = AL_PLAYING;
    while (state == AL_PLAYING || state == AL_INITIAL) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      alGetSourcei(source, AL_SOURCE_STATE, &state);
      if (alGetError() != AL_NO_ERROR) {
        ok = false;
        break;
      }
    }
  }
  if (wait || !ok) {
    alSourceStop(source);
    alDeleteSources(1, &source);
    alDeleteBuffers(1, &buffer);
  } else {
    sources_.push_back(source);
    buffers_.push_back(buffer);
  }
  return ok;
}

bool playLive(const AudioBuffer& audio, std::string* out_warning) {
  static std::atomic<bool> warned{false};
  LivePlayer player;
  if (!player.available()) {
    if (out_warning && !warned.exchange(true)) *out_warning = player.status();
    return false;
  }
  return player.play(audio, true);
}

}  // namespace anima::audio
