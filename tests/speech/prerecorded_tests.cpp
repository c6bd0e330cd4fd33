#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>

#include "audio/wav.h"
#include "speech/flite_voice.h"
#include "speech/prerecorded.h"

using namespace anima;
using namespace anima::speech;

namespace {

std::filesystem::path freshDir(const char* name) {
  auto dir = std::filesystem::path(ANIMA_BINARY_DIR) / "tests_speech_tmp" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

void writeText(const std::filesystem::path& p, std::string_view text) {
  std::ofstream(p, std::ios::binary) << text;
}

// A stereo 22.05 kHz line of `seconds` (a quiet tone: the content does not matter here).
std::filesystem::path writeLine(const std::filesystem::path& dir, double seconds) {
  audio::AudioBuffer b{22050, 2, {}};
  for (size_t i = 0; i < static_cast<size_t>(seconds * 22050); ++i) {
    const float v = 0.1f * static_cast<float>(std::sin(0.05 * static_cast<double>(i)));
    b.samples.push_back(v);
    b.samples.push_back(v);
  }
  const auto p = dir / "line.wav";
  REQUIRE_FALSE(audio::writeWav(p, b).has_value());
  return p;
}

markup::Behavior lineSpeech() {
  markup::Behavior b;
  b.type = markup::BehaviorType::Speech;
  b.text = "Hello there, friend.";
  b.audio_ref = "line.wav";
  markup::SpeechMarker m;
  m.id = "tm1";
  m.word_index = 1;
  b.markers.push_back(m);
  return b;
}

}  // namespace

TEST_SUITE("speech") {
  TEST_CASE("aPrerecordedWavWithPollyMarksGivesExactlyThoseVisemesAndWords") {
    const auto dir = freshDir("polly");
    const auto wav = writeLine(dir, 1.5);
    writeText(dir / "line.marks",
              "{\"time\":0,\"type\":\"sentence\",\"start\":0,\"end\":20,\"value\":\"Hello there, friend.\"}\n"
              "{\"time\":6,\"type\":\"word\",\"start\":0,\"end\":5,\"value\":\"Hello\"}\n"
              "{\"time\":6,\"type\":\"viseme\",\"value\":\"k\"}\n"
              "{\"time\":100,\"type\":\"viseme\",\"value\":\"e\"}\n"
              "{\"time\":250,\"type\":\"viseme\",\"value\":\"t\"}\n"
              "{\"time\":400,\"type\":\"word\",\"start\":6,\"end\":11,\"value\":\"there\"}\n"
              "{\"time\":400,\"type\":\"viseme\",\"value\":\"T\"}\n"
              "{\"time\":550,\"type\":\"viseme\",\"value\":\"E\"}\n"
              "{\"time\":800,\"type\":\"word\",\"start\":13,\"end\":19,\"value\":\"friend\"}\n"
              "{\"time\":800,\"type\":\"viseme\",\"value\":\"f\"}\n"
              "{\"time\":1300,\"type\":\"viseme\",\"value\":\"sil\"}\n");
    const PrerecordedResult r = loadPrerecorded(wav, lineSpeech());
    REQUIRE(r.speech.has_value());
    const PrerecordedSpeech& s = *r.speech;
    CHECK(s.timing == TimingSource::PollyMarks);
    CHECK_FALSE(s.timing_warning);
    CHECK(s.file_channels == 2);
    CHECK(s.audio.duration_s == doctest::Approx(1.5).epsilon(0.001));
    using face::Viseme;
    const std::vector<std::pair<double, Viseme>> want = {{0.006, Viseme::kk}, {0.1, Viseme::E},  {0.25, Viseme::DD},
                                                         {0.4, Viseme::TH},   {0.55, Viseme::E}, {0.8, Viseme::FF},
                                                         {1.3, Viseme::sil}};
    REQUIRE(s.visemes.size() == want.size());
    for (size_t i = 0; i < want.size(); ++i) {
      CHECK(s.visemes[i].start_s == doctest::Approx(want[i].first));
      CHECK(s.visemes[i].viseme == want[i].second);
      CHECK(s.visemes[i].end_s == doctest::Approx(i + 1 < want.size() ? want[i + 1].first : 1.5));
    }
    CHECK(face::validVisemeKeys(s.visemes));
    CHECK(s.audio.word_starts_s == std::vector<double>{0.006, 0.4, 0.8});
    CHECK(s.audio.marker_s == std::vector<double>{0.4});
    CHECK(s.notes.empty());
  }

  TEST_CASE("aWavWithoutATimingFileGivesFlitePhonesStretchedToItsLengthAndAWarningFlag") {
    const auto dir = freshDir("bare");
    const auto wav = writeLine(dir, 3.0);
    const PrerecordedResult r = loadPrerecorded(wav, lineSpeech());
    REQUIRE(r.speech.has_value());
    const PrerecordedSpeech& s = *r.speech;
    CHECK(s.timing == TimingSource::FliteStretched);
    CHECK(s.timing_warning);
    REQUIRE(!s.audio.phones.empty());
    CHECK(s.audio.phones.front().start_s == 0.0);
    CHECK(s.audio.phones.back().end_s == doctest::Approx(3.0));
    for (size_t i = 1; i < s.audio.phones.size(); ++i)
      CHECK(s.audio.phones[i].start_s == doctest::Approx(s.audio.phones[i - 1].end_s));
    // Flite's own timing of the text is shorter: the phones were stretched, in proportion.
    const SpeechAudio flite = FliteVoice().renderText("Hello there, friend.");
    REQUIRE(flite.phones.size() == s.audio.phones.size());
    const double k = 3.0 / flite.duration_s;
    CHECK(s.audio.phones[3].end_s == doctest::Approx(flite.phones[3].end_s * k));
    REQUIRE(s.audio.word_starts_s.size() == 3);
    CHECK(s.audio.marker_s[0] == s.audio.word_starts_s[1]);
    CHECK(!s.visemes.empty());
    CHECK(face::validVisemeKeys(s.visemes));
  }

  TEST_CASE("rhubarbTsvAndJsonGiveTheirMouthShapes") {
    std::vector<face::VisemeKey> tsv, json;
    std::vector<std::string> notes;
    CHECK(parseRhubarbTsv("0.00\tX\n0.05\tD\n0.27\tC\nbad line\n0.31\tB\n0.43\tX\n", 0.6, tsv, notes));
    REQUIRE(tsv.size() == 5);
    CHECK(tsv[1].viseme == face::Viseme::aa);
    CHECK(tsv[1].start_s == doctest::Approx(0.05));
    CHECK(tsv[1].end_s == doctest::Approx(0.27));
    CHECK(tsv[4].end_s == doctest::Approx(0.6));
    REQUIRE(notes.size() == 1);
    CHECK(notes[0].find("line 4") != std::string::npos);
    CHECK(parseRhubarbJson(R"({"metadata":{"duration":0.6},"mouthCues":[{"start":0.00,"end":0.05,"value":"X"},
      {"start":0.05,"end":0.27,"value":"D"},{"start":0.27,"end":0.31,"value":"C"},{"start":0.31,"end":0.43,"value":"B"},
      {"start":0.43,"end":0.60,"value":"X"}]})",
                           0.6, json, notes));
    REQUIRE(json.size() == tsv.size());
    for (size_t i = 0; i < json.size(); ++i) {
      CHECK(json[i].viseme == tsv[i].viseme);
      CHECK(json[i].start_s == doctest::Approx(tsv[i].start_s));
    }
    CHECK_FALSE(parseRhubarbJson("not json", 1.0, json, notes));
  }

  TEST_CASE("aRhubarbFileNextToTheWavIsFoundAndAnUnreadableOneFallsBackToFlite") {
    const auto dir = freshDir("rhubarb");
    const auto wav = writeLine(dir, 1.0);
    writeText(dir / "line.tsv", "0.00\tX\n0.10\tA\n0.30\tF\n0.90\tX\n");
    PrerecordedResult r = loadPrerecorded(wav, lineSpeech());
    REQUIRE(r.speech.has_value());
    CHECK(r.speech->timing == TimingSource::RhubarbTsv);
    CHECK(r.speech->timing_file == dir / "line.tsv");
    CHECK(r.speech->visemes.size() == 4);
    CHECK(r.speech->visemes[1].viseme == face::Viseme::PP);
    writeText(dir / "line.json", "{ nonsense");
    r = loadPrerecorded(wav, lineSpeech());
    CHECK(r.speech->timing == TimingSource::FliteStretched);
    CHECK(r.speech->timing_warning);
    CHECK(!r.speech->notes.empty());
  }

  TEST_CASE("aMissingOrBrokenWavIsAnErrorWithACode") {
    const auto dir = freshDir("missing");
    PrerecordedResult r = loadPrerecorded(dir / "none.wav", lineSpeech());
    CHECK_FALSE(r.speech.has_value());
    REQUIRE(r.error.has_value());
    CHECK(r.error->code == audio::AudioErrorCode::CannotOpen);
    writeText(dir / "junk.wav", "RIFF....WAVEjunk");
    r = loadPrerecorded(dir / "junk.wav", lineSpeech());
    REQUIRE(r.error.has_value());
    CHECK(r.error->code == audio::AudioErrorCode::MissingChunk);
  }
}
