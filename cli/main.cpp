// The `anima` tool: subcommands of DESIGN.md (CLI), parsed with CLI11. Each subcommand adds
// itself from its own file (cli/commands.h); this file only assembles them and maps errors.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>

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
    "  serve [--port P] [-c CHAR.glb] [--stdio] [--fps N] [--no-idle] [--character ID]...\n"
    "                                      the live protocol on 127.0.0.1 (docs/SERVER.md)\n"
    "schedule, perform and realize also take --scene F.json and --event NAME=VALUE@T (repeatable).\n";

// The top level keeps its one-screen summary; subcommands get CLI11's generated help.
class Formatter : public CLI::Formatter {
 public:
  std::string make_help(const CLI::App* app, std::string name, CLI::AppFormatMode mode) const override {
    if (app->get_parent() == nullptr) return kUsage;
    return CLI::Formatter::make_help(app, std::move(name), mode);
  }
};

}  // namespace

int main(int argc, char** argv) {
  std::ios::sync_with_stdio(false);
  if (argc < 2) {
    std::cerr << kUsage;
    return 2;
  }
  CLI::App app("Anima: a behaviour-markup realizer", "anima");
  app.formatter(std::make_shared<Formatter>());
  app.set_version_flag("--version", "anima " ANIMA_VERSION);
  int exit_status = 0;
  anima::cli::addCheckCommand(app, exit_status);
  anima::cli::addScheduleCommand(app, exit_status);
  anima::cli::addPerformCommand(app, exit_status);
  anima::cli::addRealizeCommand(app, exit_status);
  anima::cli::addCharacterCommand(app, exit_status);
  anima::cli::addLexiconCommand(app, exit_status);
  anima::cli::addServeCommand(app, exit_status);
  app.add_subcommand("help", "")->group("")->callback([] { std::cout << kUsage; });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version arrive here as successes; every other parse error is a usage error.
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (app.get_subcommands().empty()) {
    std::cerr << kUsage;
    return 2;
  }
  return exit_status;
}
