// Mixing speeches on the realizer clock. The loopback path follows OpenAL Soft's
// ALC_SOFT_loopback extension (alcLoopbackOpenDeviceSOFT, alcRenderSamplesSOFT): the mix is
// rendered in the caller's thread into memory, a source started exactly at the frame its speech
// starts. Sources are head-relative at the listener with no distance model, so OpenAL applies
// only their gains; stereo output plays two-channel buffers with AL_DIRECT_CHANNELS_SOFT, the
// same signal on both sides, as the software mix does.
#include "audio/mixer.h"

#include <AL/al.h>
#include <AL/alc.h>
#include <AL/alext.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <numeric>
#include <optional>
#include <vector>

#include "audio/resample.h"

namespace anima::audio {
namespace {

// An input resampled to the output rate, with its first frame on the output timeline.
struct Placed {
  std::vector<float> samples;  // mono, output rate
  int64_t first_frame = 0;     // may be negative: that part is cut off
  float gain = 1.0f;
};

std::vector<Placed> place(std::span<const MixInput> inputs, const MixOptions& options, size_t& out_frames) {
  std::vector<Placed> placed;
  placed.reserve(inputs.size());
  double end_s = std::max(0.0, options.min_duration_s);
  out_frames = static_cast<size_t>(std::llround(end_s * options.sample_rate_hz));
  for (const MixInput& in : inputs) {
    if (in.samples.empty() || in.sample_rate_hz <= 0 || !std::isfinite(in.start_s)) continue;
    Placed p;
    resample(in.samples, in.sample_rate_hz, options.sample_rate_hz, p.samples);
    p.first_frame = std::llround(in.start_s * options.sample_rate_hz);
    p.gain = std::isfinite(in.gain) ? std::max(0.0f, in.gain) : 0.0f;
    const int64_t last = p.first_frame + static_cast<int64_t>(p.samples.size());
    if (last <= 0) continue;
    out_frames = std::max(out_frames, static_cast<size_t>(last));
    placed.push_back(std::move(p));
  }
  return placed;
}

int outputChannels(const MixOptions& options) { return options.channels >= 2 ? 2 : 1; }

void mixInto(const std::vector<Placed>& placed, int channels, AudioBuffer& out) {
  const auto frames = static_cast<int64_t>(out.frames());
  for (const Placed& p : placed) {
    const int64_t from = std::max<int64_t>(0, -p.first_frame);
    for (int64_t k = from; k < static_cast<int64_t>(p.samples.size()); ++k) {
      const int64_t f = p.first_frame + k;
      if (f >= frames) break;
      const float v = p.samples[static_cast<size_t>(k)] * p.gain;
      for (int c = 0; c < channels; ++c) out.samples[static_cast<size_t>(f * channels + c)] += v;
    }
  }
}

// OpenAL keeps one current context per process: renderings are serialized and the caller's
// context is restored afterwards.
std::mutex& openAlMutex() {
  static std::mutex m;
  return m;
}

struct LoopbackFns {
  LPALCLOOPBACKOPENDEVICESOFT open = nullptr;
  LPALCISRENDERFORMATSUPPORTEDSOFT supported = nullptr;
  LPALCRENDERSAMPLESSOFT render = nullptr;
};

std::optional<LoopbackFns> loopbackFunctions() {
  if (alcIsExtensionPresent(nullptr, "ALC_SOFT_loopback") != ALC_TRUE) return std::nullopt;
  LoopbackFns f;
  f.open = reinterpret_cast<LPALCLOOPBACKOPENDEVICESOFT>(alcGetProcAddress(nullptr, "alcLoopbackOpenDeviceSOFT"));
  f.supported =
      reinterpret_cast<LPALCISRENDERFORMATSUPPORTEDSOFT>(alcGetProcAddress(nullptr, "alcIsRenderFormatSupportedSOFT"));
  f.render = reinterpret_cast<LPALCRENDERSAMPLESSOFT>(alcGetProcAddress(nullptr, "alcRenderSamplesSOFT"));
  if (!f.open || !f.supported || !f.render) return std::nullopt;
  return f;
}

// The loopback rendering; false (and a reason) when any step is refused, out then untouched.
bool renderLoopback(const std::vector<Placed>& placed, const MixOptions& options, AudioBuffer& out,
                    std::string& why) {
  std::lock_guard<std::mutex> lock(openAlMutex());
  const std::optional<LoopbackFns> fns = loopbackFunctions();
  if (!fns) {
    why = "OpenAL Soft's ALC_SOFT_loopback extension is not available";
    return false;
  }
  const int channels = outputChannels(options);
  const ALCenum channel_format = channels == 2 ? ALC_STEREO_SOFT : ALC_MONO_SOFT;
  ALCdevice* device = fns->open(nullptr);
  if (!device) {
    why = "OpenAL Soft refused a loopback device";
    return false;
  }
  if (fns->supported(device, options.sample_rate_hz, channel_format, ALC_FLOAT_SOFT) != ALC_TRUE) {
    alcCloseDevice(device);
    why = "OpenAL Soft cannot render float samples at " + std::to_string(options.sample_rate_hz) + " Hz";
    return false;
  }
  const ALCint attrs[] = {ALC_FREQUENCY,       options.sample_rate_hz,
                          ALC_FORMAT_CHANNELS_SOFT, channel_format,
                          ALC_FORMAT_TYPE_SOFT, ALC_FLOAT_SOFT,
                          ALC_HRTF_SOFT,        ALC_FALSE,
                          ALC_OUTPUT_LIMITER_SOFT, ALC_FALSE,
                          0};
  ALCcontext* context = alcCreateContext(device, attrs);
  ALCcontext* previous = alcGetCurrentContext();
  if (!context || alcMakeContextCurrent(context) != ALC_TRUE) {
    if (context) alcDestroyContext(context);
    alcCloseDevice(device);
    why = "OpenAL Soft refused a loopback context";
    return false;
  }
  bool ok = alIsExtensionPresent("AL_EXT_float32") == AL_TRUE &&
            (channels == 1 || alIsExtensionPresent("AL_SOFT_direct_channels") == AL_TRUE);
  if (!ok) why = "OpenAL Soft lacks AL_EXT_float32 or AL_SOFT_direct_channels";
  alDistanceModel(AL_NONE);
  alListenerf(AL_GAIN, 1.0f);

  std::vector<ALuint> buffers(placed.size()), sources(placed.size());
  if (ok && !placed.empty()) {
    alGenBuffers(static_cast<ALsizei>(buffers.size()), buffers.data());
    alGenSources(static_cast<ALsizei>(sources.size()), sources.data());
    ok = alGetError() == AL_NO_ERROR;
    if (!ok) why = "OpenAL Soft could not create buffers or sources";
  }
  std::vector<float> stereo;
  for (size_t i = 0; ok && i < placed.size(); ++i) {
    const Placed& p = placed[i];
    // The part before clock 0 is cut off here, so every source starts at a frame >= 0.
    const size_t skip = static_cast<size_t>(std::max<int64_t>(0, -p.first_frame));
    const std::span<const float> mono(p.samples.data() + skip, p.samples.size() - skip);
    if (channels == 2) {
      stereo.resize(mono.size() * 2);
      for (size_t k = 0; k < mono.size(); ++k) stereo[2 * k] = stereo[2 * k + 1] = mono[k];
      alBufferData(buffers[i], AL_FORMAT_STEREO_FLOAT32, stereo.data(),
                   static_cast<ALsizei>(stereo.size() * sizeof(float)), options.sample_rate_hz);
      alSourcei(sources[i], AL_DIRECT_CHANNELS_SOFT, AL_TRUE);
    } else {
      alBufferData(buffers[i], AL_FORMAT_MONO_FLOAT32, mono.data(), static_cast<ALsizei>(mono.size() * sizeof(float)),
                   options.sample_rate_hz);
    }
    alSourcei(sources[i], AL_SOURCE_RELATIVE, AL_TRUE);
    alSource3f(sources[i], AL_POSITION, 0.0f, 0.0f, 0.0f);
    alSourcef(sources[i], AL_ROLLOFF_FACTOR, 0.0f);
    alSourcef(sources[i], AL_MAX_GAIN, std::max(1.0f, p.gain));
    alSourcef(sources[i], AL_GAIN, p.gain);
    alSourcei(sources[i], AL_BUFFER, static_cast<ALint>(buffers[i]));
    ok = alGetError() == AL_NO_ERROR;
    if (!ok) why = "OpenAL Soft refused a speech buffer";
  }
  if (ok) {
    AudioBuffer rendered;
    rendered.sample_rate_hz = options.sample_rate_hz;
    rendered.channels = channels;
    rendered.samples.assign(out.frames() * static_cast<size_t>(channels), 0.0f);
    std::vector<size_t> order(placed.size());
    std::iota(order.begin(), order.end(), size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return placed[a].first_frame < placed[b].first_frame; });
    const size_t total = rendered.frames();
    size_t done = 0;
    auto renderTo = [&](size_t frame) {
      constexpr size_t kChunk = 4096;
      while (done < frame) {
        const size_t n = std::min(kChunk, frame - done);
        fns->render(device, rendered.samples.data() + done * static_cast<size_t>(channels), static_cast<ALCsizei>(n));
        done += n;
      }
    };
    for (size_t i : order) {
      renderTo(std::min(total, static_cast<size_t>(std::max<int64_t>(0, placed[i].first_frame))));
      alSourcePlay(sources[i]);
    }
    renderTo(total);
    ok = alGetError() == AL_NO_ERROR;
    if (ok) out = std::move(rendered);
    else why = "OpenAL Soft failed while rendering";
  }
  if (!sources.empty()) {
    alSourceStopv(static_cast<ALsizei>(sources.size()), sources.data());
    alDeleteSources(static_cast<ALsizei>(sources.size()), sources.data());
    alDeleteBuffers(static_cast<ALsizei>(buffers.size()), buffers.data());
  }
  alcMakeContextCurrent(previous);
  alcDestroyContext(context);
  alcCloseDevice(device);
  return ok;
}

}  // namespace

AudioBuffer mixSoftware(std::span<const MixInput> inputs, const MixOptions& options) {
  AudioBuffer out;
  out.sample_rate_hz = std::max(1, options.sample_rate_hz);
  out.channels = outputChannels(options);
  MixOptions o = options;
  o.sample_rate_hz = out.sample_rate_hz;
  size_t frames = 0;
  const std::vector<Placed> placed = place(inputs, o, frames);
  out.samples.assign(frames * static_cast<size_t>(out.channels), 0.0f);
  mixInto(placed, out.channels, out);
  return out;
}

MixResult mixSpeeches(std::span<const MixInput> inputs, const MixOptions& options) {
  MixResult result;
  MixOptions o = options;
  o.sample_rate_hz = std::max(1, options.sample_rate_hz);
  result.audio.sample_rate_hz = o.sample_rate_hz;
  result.audio.channels = outputChannels(o);
  size_t frames = 0;
  const std::vector<Placed> placed = place(inputs, o, frames);
  result.audio.samples.assign(frames * static_cast<size_t>(result.audio.channels), 0.0f);
  if (o.use_openal) {
    std::string why;
    if (renderLoopback(placed, o, result.audio, why)) {
      result.backend = MixBackend::OpenAlLoopback;
      return result;
    }
    result.warning = why + "; speech mixed in software";
  }
  result.backend = MixBackend::Software;
  mixInto(placed, result.audio.channels, result.audio);
  return result;
}

}  // namespace anima::audio
