// `anima character`: forwards to anima::character::runCharacterCommand (character/character_command.h).

#include <iostream>

#include "character/character_command.h"
#include "cli/commands.h"

namespace anima::cli {

int runCharacter(const std::vector<std::string>& args) {
  return anima::character::runCharacterCommand(args, std::cout, std::cerr);
}

}  // namespace anima::cli
