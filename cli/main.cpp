// The `anima` tool: subcommands of DESIGN.md (CLI).
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "cli/commands.h"

namespace {

constexpr const char* kUsage =
    "usage: anima <command> [options]\n"
    "  check FILE...                       parse, validate, schedule; diagnostics only\n"
    "  schedule FILE[@T]...                the solved plan as JSON on stdout\n"
    "  perform FILE[@T]... [--realtime]    BML feedback, one XML element per line\n"
    "  realize FILE[@T]... [-c CHAR.glb] [-o OUT.glb] [--fps N] [--timeline F] [--bvh F] [--feedback F]\n"
    "          [--no-idle] [--seed N] [--lexicon F]   an animated GLB of the character doing it\n"
    "  character CHAR.glb [--json]         what a character offers; --default -o F.glb writes ours\n"
    "  lexicon [--json]                    every behaviour, lexeme and default the realizer knows\n"
    "schedule and perform also take --scene F.json and --event NAME=VALUE@T (repeatable).\n";

}  // namespace

int main(int argc, char** argv) {
  std::ios::sync_with_stdio(false);
  if (argc < 2) {
    std::cerr << kUsage;
    return 2;
  }
  std::string command = argv[1];
  std::vector<std::string> args(argv + 2, argv + argc);
  if (command == "check") return anima::cli::runCheck(args);
  if (command == "schedule") return anima::cli::runSchedule(args);
  if (command == "perform") return anima::cli::runPerform(args);
  if (command == "realize") return anima::cli::runRealize(args);
  if (command == "lexicon") return anima::cli::runLexicon(args);
  if (command == "character") return anima::cli::runCharacter(args);
  if (command == "--help" || command == "-h" || command == "help") {
    std::cout << kUsage;
    return 0;
  }
  std::cerr << "anima: unknown command '" << command << "'\n" << kUsage;
  return 2;
}
