#pragma once
// Options shared by the subcommands (FILE[@T], --scene, --event), and the file reading they need.
// Each add* helper registers one option on a subcommand and parses into caller-owned storage,
// which must outlive the parse; a malformed value is a CLI11 usage error (exit 2).

#include <optional>
#include <string>
#include <vector>

#include "markup/reader.h"
#include "scheduler/scene.h"

namespace CLI {
class App;
}

namespace anima::cli {

struct Submission {
  std::string path;  // "-" = standard input
  double time_s = 0.0;  // on the realizer clock
};

// What `check`, `schedule`, `perform` (and `realize`) share.
struct RunOptions {
  std::vector<Submission> files;
  std::vector<markup::ExternalEvent> events;
  std::optional<std::string> scene_path;
  std::string tts = "flite";         // speech timing: "flite" (the voice) or "text" (the text model)
  std::vector<std::string> voices;   // --voice NAME or ID=NAME, in order
};

// FILE[@T]... as required positionals. A suffix that is not a non-negative number of seconds
// stays part of the path ("notes@home.bml").
void addTimedFiles(CLI::App& command, std::vector<Submission>& out);
// --scene F.json; repeated, the last one wins.
void addSceneOption(CLI::App& command, std::optional<std::string>& out);
// --event NAME=VALUE[@T], repeatable, one value per occurrence (so files may follow it).
void addEventOption(CLI::App& command, std::vector<markup::ExternalEvent>& out);
// --tts flite|text and --voice NAME / --voice ID=NAME (repeatable).
void addSpeechOptions(CLI::App& command, RunOptions& out);
// All of them, into one RunOptions.
void addRunOptions(CLI::App& command, RunOptions& out);

// Reads a whole file ("-" = stdin). nullopt when it cannot be read.
std::optional<std::string> readFile(const std::string& path);

// Loads --scene F.json over the default scene; problems are printed as diagnostics.
std::optional<scheduler::Scene> loadScene(const std::optional<std::string>& path);

}  // namespace anima::cli
