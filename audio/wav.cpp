// RIFF WAVE reading and writing (Microsoft/IBM RIFF specification 1991; WAVE_FORMAT_EXTENSIBLE).
// Chunks are walked by their sizes with the pad byte of odd sizes; unknown chunks are skipped.
#include "audio/wav.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>

namespace anima::audio {

std::string_view audioErrorCodeName(AudioErrorCode code) {
  switch (code) {
    case AudioErrorCode::CannotOpen: return "AUDIO_CANNOT_OPEN";
    case AudioErrorCode::NotWav: return "AUDIO_NOT_WAV";
    case AudioErrorCode::MissingChunk: return "AUDIO_MISSING_CHUNK";
    case AudioErrorCode::UnsupportedFormat: return "AUDIO_UNSUPPORTED_FORMAT";
    case AudioErrorCode::Truncated: return "AUDIO_TRUNCATED";
    case AudioErrorCode::WriteFailed: return "AUDIO_WRITE_FAILED";
    case AudioErrorCode::InvalidArgument: return "AUDIO_INVALID_ARGUMENT";
  }
  return "AUDIO_ERROR";
}

namespace {

constexpr uint16_t kFormatPcm = 1;
constexpr uint16_t kFormatFloat = 3;
constexpr uint16_t kFormatExtensible = 0xFFFE;

uint16_t u16(const unsigned char* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
uint32_t u32(const unsigned char* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) | (static_cast<uint32_t>(p[2]) << 16) |
         (static_cast<uint32_t>(p[3]) << 24);
}

WavReadResult fail(AudioErrorCode code, std::string message) {
  WavReadResult r;
  r.error = AudioError{code, std::move(message)};
  return r;
}

float sampleAt(const unsigned char* p, uint16_t format, uint16_t bits) {
  if (format == kFormatFloat) {
    if (bits == 32) {
      uint32_t v = u32(p);
      float f;
      std::memcpy(&f, &v, sizeof f);
      return std::isfinite(f) ? f : 0.0f;
    }
    uint64_t v = static_cast<uint64_t>(u32(p)) | (static_cast<uint64_t>(u32(p + 4)) << 32);
    double d;
    std::memcpy(&d, &v, sizeof d);
    return std::isfinite(d) ? static_cast<float>(d) : 0.0f;
  }
  switch (bits) {
    case 8: return (static_cast<float>(p[0]) - 128.0f) / 128.0f;
    case 16: return static_cast<float>(static_cast<int16_t>(u16(p))) / 32768.0f;
    case 24: {
      const uint32_t u = (static_cast<uint32_t>(p[0]) << 8) | (static_cast<uint32_t>(p[1]) << 16) |
                         (static_cast<uint32_t>(p[2]) << 24);
      const int32_t v = static_cast<int32_t>(u) / 256;  // sign kept, exact for these values
      return static_cast<float>(v) / 8388608.0f;
    }
    default: return static_cast<float>(static_cast<int32_t>(u32(p))) / 2147483648.0f;
  }
}

// Little-endian writes into a buffer sized beforehand (no growth while encoding).
class ByteWriter {
 public:
  explicit ByteWriter(std::vector<unsigned char>& out) : out_(out) {}
  void u16(uint32_t v) {
    out_[at_++] = static_cast<unsigned char>(v & 0xFF);
    out_[at_++] = static_cast<unsigned char>((v >> 8) & 0xFF);
  }
  void u32(uint32_t v) {
    u16(v & 0xFFFF);
    u16(v >> 16);
  }
  void tag(const char* t) {
    for (int i = 0; i < 4; ++i) out_[at_++] = static_cast<unsigned char>(t[i]);
  }

 private:
  std::vector<unsigned char>& out_;
  size_t at_ = 0;
};

}  // namespace

WavReadResult parseWav(std::span<const unsigned char> bytes) {
  const size_t n = bytes.size();
  const unsigned char* b = bytes.data();
  if (n < 12 || std::memcmp(b, "RIFF", 4) != 0 || std::memcmp(b + 8, "WAVE", 4) != 0)
    return fail(AudioErrorCode::NotWav, "not a RIFF WAVE file");
  uint16_t format = 0, channels = 0, bits = 0, block_align = 0;
  uint32_t rate = 0;
  bool have_fmt = false;
  const unsigned char* data = nullptr;
  size_t data_size = 0;
  bool truncated = false;
  size_t at = 12;
  while (at + 8 <= n) {
    const unsigned char* chunk = b + at;
    const size_t size = u32(chunk + 4);
    const size_t body = at + 8;
    const size_t avail = n - body;
    if (std::memcmp(chunk, "fmt ", 4) == 0) {
      if (size < 16 || avail < 16) return fail(AudioErrorCode::Truncated, "fmt chunk shorter than 16 bytes");
      format = u16(b + body);
      channels = u16(b + body + 2);
      rate = u32(b + body + 4);
      block_align = u16(b + body + 12);
      bits = u16(b + body + 14);
      if (format == kFormatExtensible) {
        if (size < 40 || avail < 40) return fail(AudioErrorCode::Truncated, "WAVE_FORMAT_EXTENSIBLE fmt chunk shorter than 40 bytes");
        format = u16(b + body + 24);  // the sub-format GUID starts with the format tag
      }
      have_fmt = true;
    } else if (std::memcmp(chunk, "data", 4) == 0) {
      data = b + body;
      data_size = std::min(size, avail);
      truncated = size > avail;
    }
    if (size > avail) break;
    at = body + size + (size & 1u);
  }
  if (!have_fmt) return fail(AudioErrorCode::MissingChunk, "no fmt chunk");
  if (!data) return fail(AudioErrorCode::MissingChunk, "no data chunk");
  const bool pcm_ok = format == kFormatPcm && (bits == 8 || bits == 16 || bits == 24 || bits == 32);
  const bool float_ok = format == kFormatFloat && (bits == 32 || bits == 64);
  if (!pcm_ok && !float_ok)
    return fail(AudioErrorCode::UnsupportedFormat,
                "sample format " + std::to_string(format) + " with " + std::to_string(bits) + " bits is not read");
  if (channels == 0 || rate == 0 || rate > 1'000'000)
    return fail(AudioErrorCode::UnsupportedFormat, "channels or sample rate out of range");
  const size_t bytes_per_sample = bits / 8u;
  const size_t frame_bytes = std::max<size_t>(block_align, bytes_per_sample * channels);
  if (frame_bytes < bytes_per_sample * channels) return fail(AudioErrorCode::UnsupportedFormat, "block align too small");
  const size_t frames = data_size / frame_bytes;
  WavReadResult r;
  r.truncated = truncated;
  r.audio.sample_rate_hz = static_cast<int>(rate);
  r.audio.channels = channels;
  r.audio.samples.resize(frames * channels);
  for (size_t f = 0; f < frames; ++f)
    for (size_t c = 0; c < channels; ++c)
      r.audio.samples[f * channels + c] = sampleAt(data + f * frame_bytes + c * bytes_per_sample, format, bits);
  return r;
}

WavReadResult readWav(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(AudioErrorCode::CannotOpen, "cannot open " + path.string());
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return fail(AudioErrorCode::CannotOpen, "cannot read " + path.string());
  return parseWav(bytes);
}

std::vector<unsigned char> encodeWav16(const AudioBuffer& audio) {
  const uint32_t channels = static_cast<uint32_t>(std::max(1, audio.channels));
  const uint32_t data_bytes = static_cast<uint32_t>(audio.samples.size() * 2);
  std::vector<unsigned char> out(44 + static_cast<size_t>(data_bytes));
  ByteWriter w(out);
  w.tag("RIFF");
  w.u32(36 + data_bytes);
  w.tag("WAVE");
  w.tag("fmt ");
  w.u32(16);
  w.u16(kFormatPcm);
  w.u16(channels);
  w.u32(static_cast<uint32_t>(audio.sample_rate_hz));
  w.u32(static_cast<uint32_t>(audio.sample_rate_hz) * channels * 2);
  w.u16(channels * 2);
  w.u16(16);
  w.tag("data");
  w.u32(data_bytes);
  for (float s : audio.samples) {
    const float clipped = std::isfinite(s) ? std::clamp(s, -1.0f, 1.0f) : 0.0f;
    w.u16(static_cast<uint16_t>(static_cast<int16_t>(std::lrint(clipped * 32767.0f))));
  }
  return out;
}

std::optional<AudioError> writeWav(const std::filesystem::path& path, const AudioBuffer& audio) {
  if (audio.channels < 1 || audio.sample_rate_hz < 1)
    return AudioError{AudioErrorCode::InvalidArgument, "audio has no channels or no sample rate"};
  const std::vector<unsigned char> bytes = encodeWav16(audio);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return AudioError{AudioErrorCode::WriteFailed, "cannot write " + path.string()};
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) return AudioError{AudioErrorCode::WriteFailed, "cannot write " + path.string()};
  return std::nullopt;
}

}  // namespace anima::audio
