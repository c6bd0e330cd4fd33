// The optional eSpeak NG backend (built and run only with -DANIMA_ESPEAK=ON): the same timing
// interface as Flite's, word and marker times inside the audio, phones in the viseme phone set,
// prosody changing the output, and `anima --tts espeak`.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "face/visemes.h"
#include "speech/espeak/espeak_speech_timing.h"

using namespace anima;
using namespace anima::speech;

namespace {

markup::Behavior speechOf(std::string text) {
  markup::Behavior b;
  b.id = "s1";
  b.type = markup::BehaviorType::Speech;
  b.text = std::move(text);
  return b;
}

const char* kSentence = "Welcome to my humble abode, said the old man.";

}  // namespace

TEST_SUITE("espeak") {
  TEST_CASE("eSpeakWordAndMarkerTimesAreMonotonicInsideTheAudio") {
    REQUIRE(eSpeakHasVoice("en-us"));
    CHECK(eSpeakHasVoice("en"));
    CHECK(eSpeakHasVoice("en-us+f3"));
    CHECK_FALSE(eSpeakHasVoice("no-such-voice"));
    markup::Behavior b = speechOf(kSentence);
    for (uint32_t w : {0u, 3u, 9u}) b.markers.push_back({"m" + std::to_string(w), w, NAN, {}});
    ESpeakSpeechTiming timing;
    const auto a = timing.audio(b);
    CHECK(a->sample_rate_hz >= 16000);
    CHECK(a->duration_s > 1.5);
    CHECK(a->duration_s < 6.0);
    REQUIRE(a->word_starts_s.size() == 9);
    CHECK(a->word_starts_s[0] == doctest::Approx(0.0).epsilon(0.05));
    for (size_t w = 1; w < 9; ++w) CHECK(a->word_starts_s[w] > a->word_starts_s[w - 1]);
    CHECK(a->word_starts_s[8] < a->duration_s);
    const scheduler::SpeechTimes t = timing.time(b);
    REQUIRE(t.marker_s.size() == 3);
    CHECK(t.marker_s[1] == a->word_starts_s[3]);
    CHECK(t.marker_s[2] == a->duration_s);
    CHECK(t.duration_s == a->duration_s);
    CHECK(timing.syntheses() == 1);  // time() used the cached rendering
  }

  TEST_CASE("eSpeakPhonesAreVisemePhonesContiguousOverTheAudio") {
    const auto a = ESpeakSpeechTiming().audio(speechOf(kSentence));
    REQUIRE(a->phones.size() > 20);
    CHECK(a->phones.front().start_s == 0.0);
    CHECK(a->phones.back().end_s == a->duration_s);
    size_t known = 0;
    for (size_t i = 0; i < a->phones.size(); ++i) {
      if (i > 0) CHECK(a->phones[i].start_s == a->phones[i - 1].end_s);
      if (a->phones[i].name != "pau") {
        // hh has no shape of its own: visemesFromPhones gives it the next phone's.
        CHECK_MESSAGE((a->phones[i].name == "hh" || face::visemeOfPhone(a->phones[i].name).has_value()), a->phones[i].name);
        ++known;
      }
    }
    CHECK(known > 20);
  }

  TEST_CASE("eSpeakSlowRateAndBreaksLengthenTheSpeechAndTheSameInputGivesTheSameTiming") {
    const auto rendered = ESpeakSpeechTiming().audio(speechOf(kSentence));
    const SpeechAudio& plain = *rendered;
    markup::Behavior slow = speechOf(kSentence);
    slow.prosody.push_back({0, 9, "rate", "slow", 0.5});
    const auto slowed = ESpeakSpeechTiming().audio(slow);
    CHECK(slowed->duration_s > plain.duration_s * 1.4);
    markup::Behavior paused = speechOf(kSentence);
    paused.prosody.push_back({3, 3, "break", "0.7", 1.0});
    const auto p = ESpeakSpeechTiming().audio(paused);
    CHECK(p->word_starts_s[3] - p->word_starts_s[2] > plain.word_starts_s[3] - plain.word_starts_s[2] + 0.6);
    // The same timing within 20 ms (the samples, and so the trimmed silence, carry eSpeak's state over).
    const auto again = ESpeakSpeechTiming().audio(speechOf(kSentence));
    REQUIRE(again->word_starts_s.size() == plain.word_starts_s.size());
    for (size_t w = 0; w < plain.word_starts_s.size(); ++w)
      CHECK(std::abs(again->word_starts_s[w] - plain.word_starts_s[w]) < 0.02);
    CHECK(again->duration_s == doctest::Approx(plain.duration_s).epsilon(0.02));
  }

  TEST_CASE("ttsEspeakSchedulesWithTheVoiceAndAnUnknownVoiceIsAUsageError") {
    const std::string doc = std::string(ANIMA_TEST_DATA) + "/conformance/fml/01_minimal_talk.fml";
    auto run = [](const std::string& cmd) {
      std::string out;
      FILE* p = popen(cmd.c_str(), "r");
      REQUIRE(p != nullptr);
      char buf[4096];
      size_t n;
      while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
      const int st = pclose(p);
      return std::pair{WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
    };
    const auto [text_status, text_out] = run(std::string("'") + ANIMA_CLI + "' schedule --tts text '" + doc + "'");
    const auto [status, out] = run(std::string("'") + ANIMA_CLI + "' schedule --tts espeak --voice en+f3 '" + doc + "'");
    CHECK(status == 0);
    CHECK(out.find("\"end\"") != std::string::npos);
    CHECK(out != text_out);  // timed by the voice, not the text model
    const auto [bad_status, bad_out] = run(std::string("'") + ANIMA_CLI + "' schedule --tts espeak --voice nobody '" + doc + "' 2>&1");
    CHECK(bad_status == 2);
    CHECK(bad_out.find("eSpeak NG has no voice \"nobody\"") != std::string::npos);
  }
}
