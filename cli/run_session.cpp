#include "cli/run_session.h"

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "markup/diagnostics.h"
#include "markup/reader.h"
#include "speech/voices.h"
#if defined(ANIMA_HAVE_ESPEAK)
#include "speech/espeak/espeak_speech_timing.h"
#endif

namespace anima::cli {

std::optional<realizer::Session> runSession(const RunOptions& args, std::shared_ptr<const realizer::LexemeResolver> lexemes,
                                            std::shared_ptr<const speech::SynthesizedSpeechTiming>* out_tts,
                                            std::shared_ptr<const speech::PrerecordedSpeechTiming>* out_recorded) {
  auto scene = loadScene(args.scene_path);
  if (!scene) return std::nullopt;
  std::vector<Submission> files = args.files;
  std::stable_sort(files.begin(), files.end(), [](const Submission& a, const Submission& b) { return a.time_s < b.time_s; });
  std::vector<std::optional<std::string>> bytes;
  for (const auto& f : files) bytes.push_back(readFile(f.path));
  // A gaze or pointing target may name another character of the run (it means that character's
  // head): every character the documents name is a target, unless the scene defines the name.
  std::vector<std::string> characters;
  for (size_t i = 0; i < files.size(); ++i) {
    if (!bytes[i]) continue;
    markup::ReadOptions ro;
    ro.file = files[i].path;
    markup::Diagnostics scratch;
    const markup::Document doc = markup::readDocument(*bytes[i], ro, scratch);
    auto add = [&](const std::string& id) {
      if (id.empty()) return;
      if (std::find(characters.begin(), characters.end(), id) == characters.end()) characters.push_back(id);
      if (!scene->has(id)) scene->targets[id] = {0.0, 1.6, 1.0};
    };
    for (const auto& block : doc.blocks) {
      add(block.character);
      for (const auto& b : block.behaviors) add(b.character);
    }
  }
  realizer::SessionOptions options;
  options.scene = std::move(*scene);
  options.events = args.events;
  options.lexemes = std::move(lexemes);
#if defined(ANIMA_HAVE_ESPEAK)
  if (args.tts == "espeak") {
    // --voice NAME for every character, ID=NAME for one (checked when parsed).
    std::string all(speech::kDefaultESpeakVoice);
    for (const auto& v : args.voices)
      if (v.find('=') == std::string::npos) all = v;
    auto tts = std::make_shared<speech::ESpeakSpeechTiming>(all);
    for (const auto& v : args.voices)
      if (const size_t eq = v.find('='); eq != std::string::npos) tts->setVoice(v.substr(0, eq), v.substr(eq + 1));
    options.speech = tts;
    if (out_tts) *out_tts = tts;
  }
#endif
  if (args.tts == "flite") {
    speech::VoiceOptions voices;
    for (const auto& v : args.voices) speech::parseVoiceOption(v, voices);  // checked when parsed
    auto tts = std::make_shared<speech::FliteSpeechTiming>(voices.all ? *voices.all : speech::FliteVoice());
    for (const auto& a : speech::assignVoices(characters, voices)) tts->setVoice(a.character, a.voice);
    options.speech = tts;
    if (out_tts) *out_tts = tts;
  }
  std::shared_ptr<const scheduler::SpeechTiming> voice = options.speech;
  if (!voice) voice = std::make_shared<scheduler::TextSpeechModel>();
  auto recorded = std::make_shared<speech::PrerecordedSpeechTiming>(voice);
  options.speech = recorded;
  if (out_recorded) *out_recorded = recorded;
  std::optional<realizer::Session> session(std::in_place, std::move(options));
  for (size_t i = 0; i < files.size(); ++i) {
    const Submission& f = files[i];
    std::string name = f.path == "-" ? std::string("-") : f.path;
    std::string base = f.path == "-" ? std::string(".") : std::filesystem::path(f.path).parent_path().string();
    if (!bytes[i]) {
      session->submitUnreadable(name, f.time_s);
      continue;
    }
    session->submit(*bytes[i], name, base, f.time_s);
  }
  return session;
}

void printDiagnostics(const realizer::SessionResult& result) {
  for (const auto& issue : result.issues) std::cerr << markup::formatDiagnostic(issue.diagnostic) << '\n';
}

}  // namespace anima::cli
