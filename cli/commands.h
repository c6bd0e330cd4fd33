#pragma once
// Subcommands of the `anima` tool (DESIGN.md, CLI). Each file cli/<name>_command.cpp registers
// one subcommand, its options and its --help with one add*Command function; main.cpp calls them.
// The subcommand's callback runs it and stores its exit status in exit_status (0 ok, 1 the input
// had errors, 2 usage error), which must outlive the parse. Output goes to stdout/stderr.

namespace CLI {
class App;
}

namespace anima::cli {

void addCheckCommand(CLI::App& app, int& exit_status);
void addScheduleCommand(CLI::App& app, int& exit_status);
void addPerformCommand(CLI::App& app, int& exit_status);
// `anima realize` (cli/realize_command.cpp)
void addRealizeCommand(CLI::App& app, int& exit_status);
void addLexiconCommand(CLI::App& app, int& exit_status);
// Forwards to anima::character::runCharacterCommand, which parses its own arguments.
void addCharacterCommand(CLI::App& app, int& exit_status);
// `anima serve` (cli/serve_command.cpp, server/): the live protocol of docs/SERVER.md.
void addServeCommand(CLI::App& app, int& exit_status);

}  // namespace anima::cli
