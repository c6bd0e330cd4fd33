#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "audio/mixer.h"
#include "audio/player.h"
#include "audio/resample.h"

using namespace anima::audio;

namespace {

std::vector<float> tone(int rate, double seconds, double hz, float amplitude) {
  std::vector<float> v(static_cast<size_t>(seconds * rate));
  for (size_t i = 0; i < v.size(); ++i)
    v[i] = amplitude * static_cast<float>(std::sin(2 * M_PI * hz * static_cast<double>(i) / rate));
  return v;
}

// First frame whose 1 ms RMS exceeds threshold (channel 0), in seconds; -1 when none.
double onset_s(const AudioBuffer& b, double threshold) {
  const size_t win = static_cast<size_t>(b.sample_rate_hz / 1000);
  for (size_t f = 0; f + win <= b.frames(); f += win / 2) {
    double e = 0;
    for (size_t k = 0; k < win; ++k) {
      const double x = b.samples[(f + k) * static_cast<size_t>(b.channels)];
      e += x * x;
    }
    if (std::sqrt(e / static_cast<double>(win)) > threshold) return static_cast<double>(f) / b.sample_rate_hz;
  }
  return -1;
}

// Amplitude of frequency hz in channel 0 over [from_s, to_s) (a single DFT bin).
double bin(const AudioBuffer& b, double hz, double from_s, double to_s) {
  double re = 0, im = 0;
  const auto a = static_cast<size_t>(from_s * b.sample_rate_hz), e = static_cast<size_t>(to_s * b.sample_rate_hz);
  for (size_t f = a; f < e && f < b.frames(); ++f) {
    const double t = static_cast<double>(f) / b.sample_rate_hz;
    re += b.samples[f * static_cast<size_t>(b.channels)] * std::cos(2 * M_PI * hz * t);
    im += b.samples[f * static_cast<size_t>(b.channels)] * std::sin(2 * M_PI * hz * t);
  }
  return 2 * std::hypot(re, im) / static_cast<double>(e - a);
}

}  // namespace

TEST_SUITE("audio") {
  TEST_CASE("resamplingKeepsATonesFrequencyAndAmplitudeAndTheLength") {
    const std::vector<float> in = tone(16000, 1.0, 440.0, 0.5f);
    const std::vector<float> out = resample(in, 16000, 22050);
    CHECK(out.size() == 22050);
    AudioBuffer b{22050, 1, out};
    CHECK(bin(b, 440.0, 0.1, 0.9) == doctest::Approx(0.5).epsilon(0.02));
    CHECK(bin(b, 600.0, 0.1, 0.9) < 0.01);
    CHECK(resample(in, 16000, 8000).size() == 8000);
  }

  TEST_CASE("loopbackRenderingWorksHeadlessAndEqualsTheSoftwareMix") {
    const std::vector<float> a = tone(16000, 0.5, 300.0, 0.4f);
    const MixInput inputs[] = {{a, 16000, 0.25, 0.5f}};
    for (int channels : {1, 2}) {
      MixOptions o;
      o.channels = channels;
      const MixResult r = mixSpeeches(inputs, o);
      CHECK(r.backend == MixBackend::OpenAlLoopback);
      CHECK(r.warning.empty());
      const AudioBuffer soft = mixSoftware(inputs, o);
      REQUIRE(r.audio.samples.size() == soft.samples.size());
      CHECK(r.audio.channels == channels);
      double worst = 0;
      for (size_t i = 0; i < soft.samples.size(); ++i)
        worst = std::max(worst, std::abs(static_cast<double>(r.audio.samples[i] - soft.samples[i])));
      CHECK(worst < 1e-3);
    }
  }

  TEST_CASE("mixerPlacesASpeechAtItsStartTime") {
    const std::vector<float> a = tone(16000, 0.3, 250.0, 0.5f);
    for (double start : {0.0, 0.37, 1.234}) {
      const MixInput inputs[] = {{a, 16000, start, 1.0f}};
      const MixResult r = mixSpeeches(inputs, MixOptions{});
      CAPTURE(start);
      CHECK(std::abs(onset_s(r.audio, 0.05) - start) < 0.010);
      CHECK(r.audio.duration_s() == doctest::Approx(start + 0.3).epsilon(0.001));
    }
  }

  TEST_CASE("twoSpeechesMixedAreBothPresentWithTheirGains") {
    const std::vector<float> a = tone(16000, 1.0, 300.0, 0.4f);
    const std::vector<float> b = tone(8000, 1.0, 700.0, 0.4f);
    const MixInput inputs[] = {{a, 16000, 0.0, 1.0f}, {b, 8000, 0.5, 0.5f}};
    const MixResult r = mixSpeeches(inputs, MixOptions{});
    CHECK(r.audio.duration_s() == doctest::Approx(1.5).epsilon(0.001));
    CHECK(bin(r.audio, 300.0, 0.1, 0.4) == doctest::Approx(0.4).epsilon(0.05));
    CHECK(bin(r.audio, 700.0, 0.1, 0.4) < 0.01);
    CHECK(bin(r.audio, 300.0, 0.6, 0.9) == doctest::Approx(0.4).epsilon(0.05));
    CHECK(bin(r.audio, 700.0, 0.6, 0.9) == doctest::Approx(0.2).epsilon(0.05));
    CHECK(bin(r.audio, 700.0, 1.1, 1.4) == doctest::Approx(0.2).epsilon(0.05));
  }

  TEST_CASE("mixerCutsWhatComesBeforeClockZeroAndHonoursAMinimumDuration") {
    const std::vector<float> a = tone(16000, 0.5, 300.0, 0.4f);
    const MixInput inputs[] = {{a, 16000, -0.25, 1.0f}};
    MixOptions o;
    o.min_duration_s = 2.0;
    const MixResult r = mixSpeeches(inputs, o);
    CHECK(r.audio.duration_s() == doctest::Approx(2.0).epsilon(0.001));
    CHECK(bin(r.audio, 300.0, 0.0, 0.2) == doctest::Approx(0.4).epsilon(0.05));
    CHECK(bin(r.audio, 300.0, 0.3, 1.0) < 0.01);
    CHECK(mixSpeeches({}, MixOptions{}).audio.samples.empty());
  }

  TEST_CASE("livePlaybackWithoutAnOutputDeviceSaysSoOnceAndDoesNotCrash") {
    LivePlayer player;
    AudioBuffer b{16000, 1, tone(16000, 0.05, 440.0, 0.1f)};
    if (player.available()) {
      MESSAGE("an output device exists: " << player.status());
      CHECK_FALSE(player.takeWarning().has_value());
      return;
    }
    CHECK_FALSE(player.status().empty());
    const std::optional<std::string> first = player.takeWarning();
    REQUIRE(first.has_value());
    CHECK(first->find("no audio output device") != std::string::npos);
    CHECK_FALSE(player.takeWarning().has_value());
    CHECK_FALSE(player.play(b));
    std::string w1, w2;
    CHECK_FALSE(playLive(b, &w1));
    CHECK_FALSE(playLive(b, &w2));
    CHECK_FALSE(w1.empty());
    CHECK(w2.empty());
  }
}
