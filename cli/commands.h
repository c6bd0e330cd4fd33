#pragma once
// Subcommands of the `anima` tool. Each takes the arguments after the subcommand name and
// returns the exit status (0 ok, 1 input had errors, 2 usage error). Output to stdout/stderr.

#include <string>
#include <vector>

namespace anima::cli {

int runCheck(const std::vector<std::string>& args);
int runSchedule(const std::vector<std::string>& args);
int runPerform(const std::vector<std::string>& args);
// `anima realize FILE[@T]... [-c CHAR] [-o OUT.glb] ...` (cli/realize_command.cpp)
int runRealize(const std::vector<std::string>& args);
int runLexicon(const std::vector<std::string>& args);
// `anima character CHAR.glb [--json]`, `anima character --default -o F.glb` (cli/character_command.cpp)
int runCharacter(const std::vector<std::string>& args);

}  // namespace anima::cli
