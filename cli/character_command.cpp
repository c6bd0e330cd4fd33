// `anima character`: forwards to anima::character::runCharacterCommand (character/character_command.h),
// which parses its own arguments and answers --help itself.

#include <CLI/CLI.hpp>
#include <iostream>

#include "character/character_command.h"
#include "cli/commands.h"

namespace anima::cli {

void addCharacterCommand(CLI::App& app, int& exit_status) {
  CLI::App* command = app.add_subcommand("character", "what a character offers; --default -o F.glb writes ours");
  command->set_help_flag();
  command->prefix_command();
  command->callback([command, &exit_status] {
    exit_status = anima::character::runCharacterCommand(command->remaining(), std::cout, std::cerr);
  });
}

}  // namespace anima::cli
