#pragma once
// Command-line parsing shared by the subcommands: FILE[@T], --scene, --event, flags.

#include <optional>
#include <string>
#include <vector>

#include "markup/reader.h"
#include "scheduler/scene.h"

namespace anima::cli {

struct Submission {
  std::string path;  // "-" = standard input
  double time_s = 0.0;
};

struct RunArgs {
  std::vector<Submission> files;
  std::vector<markup::ExternalEvent> events;
  std::optional<std::string> scene_path;
  bool realtime = false;
  bool json = false;
  std::vector<std::string> extra;  // options a subcommand handles itself
};

// Parses the common options. On a usage error prints it to stderr and returns nullopt.
// allow_time: FILE@T accepted; allowed_flags: extra boolean flags ("--realtime").
std::optional<RunArgs> parseRunArgs(const std::vector<std::string>& args, bool allow_time,
                                    const std::vector<std::string>& allowed_flags);

// Reads a whole file ("-" = stdin). nullopt when it cannot be read.
std::optional<std::string> readFile(const std::string& path);

// Loads --scene F.json over the default scene; problems are printed as diagnostics.
std::optional<scheduler::Scene> loadScene(const std::optional<std::string>& path);

}  // namespace anima::cli
