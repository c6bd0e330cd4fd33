#include "cli/options.h"

#include "realizer/scene_file.h"
#include "speech/voices.h"
#if defined(ANIMA_HAVE_ESPEAK)
#include "speech/espeak/espeak_speech_timing.h"
#endif

#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

namespace anima::cli {
namespace {

std::optional<double> parseTime(std::string_view s) {
  if (s.empty()) return std::nullopt;
  double v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v) || v < 0) return std::nullopt;
  return v;
}

Submission parseSubmission(const std::string& arg) {
  Submission s{arg, 0.0};
  size_t at = arg.rfind('@');
  if (at != std::string::npos && at + 1 < arg.size()) {
    if (auto t = parseTime(std::string_view(arg).substr(at + 1))) {
      s.path = arg.substr(0, at);
      s.time_s = *t;
    }
  }
  return s;
}

markup::ExternalEvent parseEvent(const std::string& v) {
  size_t eq = v.find('='), at = v.rfind('@');
  if (eq == std::string::npos || eq == 0) throw CLI::ValidationError("--event wants NAME=VALUE@T, got '" + v + "'");
  markup::ExternalEvent ev;
  ev.name = v.substr(0, eq);
  if (at != std::string::npos && at > eq) {
    auto t = parseTime(std::string_view(v).substr(at + 1));
    if (!t) throw CLI::ValidationError("--event time must be a non-negative number of seconds in '" + v + "'");
    ev.time_s = *t;
    ev.value = v.substr(eq + 1, at - eq - 1);
  } else {
    ev.value = v.substr(eq + 1);
  }
  return ev;
}

}  // namespace

void addTimedFiles(CLI::App& command, std::vector<Submission>& out) {
  command
      .add_option_function<std::vector<std::string>>(
          "FILE[@T]",
          [&out](const std::vector<std::string>& args) {
            for (const auto& a : args) out.push_back(parseSubmission(a));
          },
          "markup file, or - for standard input; @T submits it at T seconds of the realizer clock")
      ->required();
}

void addSceneOption(CLI::App& command, std::optional<std::string>& out) {
  command
      .add_option_function<std::string>(
          "--scene", [&out](const std::string& path) { out = path; }, "named targets {\"targets\":{\"name\":[x,y,z]}}")
      ->type_name("F.json")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
}

void addEventOption(CLI::App& command, std::vector<markup::ExternalEvent>& out) {
  command
      .add_option_function<std::vector<std::string>>(
          "--event",
          [&out](const std::vector<std::string>& values) {
            for (const auto& v : values) out.push_back(parseEvent(v));
          },
          "an FML/MPML event at T seconds (repeatable)")
      ->type_name("NAME=VALUE@T")
      ->allow_extra_args(false);
}

namespace {

// An error message for an eSpeak NG --voice value (NAME or ID=NAME), or nullopt.
std::optional<std::string> eSpeakVoiceError([[maybe_unused]] const std::string& value) {
#if defined(ANIMA_HAVE_ESPEAK)
  const size_t eq = value.find('=');
  const std::string name = eq == std::string::npos ? value : value.substr(eq + 1);
  if (eq == 0 || !speech::eSpeakHasVoice(name)) return "eSpeak NG has no voice \"" + name + "\" (voices are languages with an optional variant: en-us, en, en-us+f3)";
  return std::nullopt;
#else
  return std::string("this anima was built without eSpeak NG (-DANIMA_ESPEAK=ON)");
#endif
}

}  // namespace

void addSpeechOptions(CLI::App& command, RunOptions& out) {
#if defined(ANIMA_HAVE_ESPEAK)
  command.add_option("--tts", out.tts, "speech timing: flite (the voice, default), espeak (eSpeak NG) or text (the text model, no audio)")
      ->check(CLI::IsMember({"flite", "espeak", "text"}));
#else
  command.add_option("--tts", out.tts, "speech timing: flite (the voice, default) or text (the text model, no audio)")
      ->check(CLI::IsMember({"flite", "text"}));
#endif
  // CLI11 runs the callbacks in the order the options were added: --tts is known here.
  command
      .add_option_function<std::vector<std::string>>(
          "--voice",
          [&out](const std::vector<std::string>& values) {
            for (const auto& v : values) {
              if (out.tts == "espeak") {
                if (auto error = eSpeakVoiceError(v)) throw CLI::ValidationError("--voice: " + *error);
              } else {
                speech::VoiceOptions check;
                if (auto error = speech::parseVoiceOption(v, check)) throw CLI::ValidationError("--voice: " + *error);
              }
              out.voices.push_back(v);
            }
          },
          "a Flite voice (kal16, kal, awb, rms, slt; with --tts espeak an eSpeak NG voice such as en-us, en or "
          "en-us+f3) for every character, or ID=NAME for one (repeatable)")
      ->type_name("NAME|ID=NAME")
      ->allow_extra_args(false);
}

void addRunOptions(CLI::App& command, RunOptions& out) {
  addSceneOption(command, out.scene_path);
  addEventOption(command, out.events);
  addSpeechOptions(command, out);
  addTimedFiles(command, out.files);
}

std::optional<std::string> readFile(const std::string& path) {
  if (path == "-") {
    std::ostringstream ss;
    ss << std::cin.rdbuf();
    return ss.str();
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return std::nullopt;
  return data;
}

std::optional<scheduler::Scene> loadScene(const std::optional<std::string>& path) {
  if (!path) return scheduler::defaultScene();
  auto text = readFile(*path);
  if (!text) {
    std::cerr << *path << ":1:1: error: cannot read scene file [IO_ERROR]\n";
    return std::nullopt;
  }
  std::string error;
  auto scene = realizer::readScene(*text, &error);
  if (!scene) std::cerr << *path << ":1:1: error: " << error << " [SCENE_INVALID]\n";
  return scene;
}

}  // namespace anima::cli
