#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "audio/wav.h"

using namespace anima::audio;

namespace {

std::filesystem::path tempFile(const char* name) {
  return std::filesystem::path(ANIMA_BINARY_DIR) / "tests_audio_tmp" / name;
}

AudioBuffer sine(int rate, int channels, double seconds, double hz) {
  AudioBuffer b;
  b.sample_rate_hz = rate;
  b.channels = channels;
  const auto frames = static_cast<size_t>(seconds * rate);
  for (size_t f = 0; f < frames; ++f)
    for (int c = 0; c < channels; ++c)
      b.samples.push_back(static_cast<float>(0.8 * std::sin(2 * M_PI * hz * (c + 1) * static_cast<double>(f) / rate)));
  return b;
}

void put16(std::vector<unsigned char>& v, unsigned x) {
  v.push_back(static_cast<unsigned char>(x & 0xFF));
  v.push_back(static_cast<unsigned char>((x >> 8) & 0xFF));
}
void put32(std::vector<unsigned char>& v, unsigned x) {
  put16(v, x & 0xFFFF);
  put16(v, x >> 16);
}

}  // namespace

TEST_SUITE("audio") {
  TEST_CASE("wavWriterRoundTripsMonoAndStereo16BitWithinOneStep") {
    std::filesystem::create_directories(tempFile("").parent_path());
    for (int channels : {1, 2}) {
      const AudioBuffer in = sine(22050, channels, 0.5, 440.0);
      const auto path = tempFile(channels == 1 ? "mono.wav" : "stereo.wav");
      REQUIRE_FALSE(writeWav(path, in).has_value());
      const WavReadResult r = readWav(path);
      REQUIRE(r.ok());
      CHECK_FALSE(r.truncated);
      CHECK(r.audio.sample_rate_hz == 22050);
      CHECK(r.audio.channels == channels);
      REQUIRE(r.audio.samples.size() == in.samples.size());
      double worst = 0;
      for (size_t i = 0; i < in.samples.size(); ++i)
        worst = std::max(worst, std::abs(static_cast<double>(r.audio.samples[i] - in.samples[i])));
      CHECK(worst <= 2.0 / 32768.0);  // half a step of rounding plus the 32767/32768 scale
      CHECK(std::filesystem::file_size(path) == 44 + in.samples.size() * 2);
    }
  }

  TEST_CASE("wavWriterClipsSamplesOutsideTheUnitRange") {
    AudioBuffer in{16000, 1, {2.0f, -3.0f, 0.0f}};
    const std::vector<unsigned char> bytes = encodeWav16(in);
    const WavReadResult r = parseWav(bytes);
    REQUIRE(r.ok());
    CHECK(r.audio.samples[0] == doctest::Approx(32767.0 / 32768.0));
    CHECK(r.audio.samples[1] == doctest::Approx(-32767.0 / 32768.0));
  }

  TEST_CASE("wavReaderReadsFloat32ExtensibleAndSkipsUnknownChunks") {
    std::vector<unsigned char> v;
    auto tag = [&](const char* t) { v.insert(v.end(), t, t + 4); };
    tag("RIFF");
    put32(v, 0);  // size not checked
    tag("WAVE");
    tag("LIST");
    put32(v, 3);
    v.insert(v.end(), {1, 2, 3, 0});  // odd size + pad byte
    tag("fmt ");
    put32(v, 40);
    put16(v, 0xFFFE);
    put16(v, 2);
    put32(v, 16000);
    put32(v, 16000 * 8);
    put16(v, 8);
    put16(v, 32);
    put16(v, 22);
    put16(v, 32);
    put32(v, 3);
    put16(v, 3);  // sub-format: IEEE float
    for (int i = 0; i < 14; ++i) v.push_back(0);
    tag("data");
    put32(v, 16);
    for (float f : {0.25f, -0.5f, 1.0f, 0.0f}) {
      uint32_t u;
      std::memcpy(&u, &f, 4);
      put32(v, u);
    }
    const WavReadResult r = parseWav(v);
    REQUIRE(r.ok());
    CHECK(r.audio.channels == 2);
    CHECK(r.audio.sample_rate_hz == 16000);
    REQUIRE(r.audio.samples.size() == 4);
    CHECK(r.audio.samples[1] == -0.5f);
    CHECK(r.audio.samples[2] == 1.0f);
  }

  TEST_CASE("wavReaderRejectsMalformedFilesWithACode") {
    const std::vector<unsigned char> junk = {'n', 'o', 't', ' ', 'a', ' ', 'w', 'a', 'v', 'e', '!', '!'};
    CHECK(parseWav(junk).error->code == AudioErrorCode::NotWav);
    CHECK(readWav("/nonexistent/x.wav").error->code == AudioErrorCode::CannotOpen);
    AudioBuffer in{16000, 1, {0.1f, 0.2f, 0.3f, 0.4f}};
    const std::vector<unsigned char> good = encodeWav16(in);
    std::vector<unsigned char> bytes = good;
    bytes[20] = 85;  // MPEG layer 3
    CHECK(parseWav(bytes).error->code == AudioErrorCode::UnsupportedFormat);
    const std::vector<unsigned char> no_data(good.begin(), good.begin() + 36);
    CHECK(parseWav(no_data).error->code == AudioErrorCode::MissingChunk);
  }

  TEST_CASE("wavReaderKeepsTheAudioOfATruncatedDataChunkAndSaysSo") {
    AudioBuffer in{16000, 1, std::vector<float>(100, 0.5f)};
    std::vector<unsigned char> bytes = encodeWav16(in);
    bytes.resize(bytes.size() - 50);
    const WavReadResult r = parseWav(bytes);
    REQUIRE(r.ok());
    CHECK(r.truncated);
    CHECK(r.audio.samples.size() == 75);
  }
}
