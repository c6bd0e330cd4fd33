#pragma once
// `anima character` (DESIGN.md, CLI and Characters):
//   anima character CHAR.glb [--json] [--map MAP.json] [-o OUT.glb]
//   anima character --default [--json] [-o OUT.glb]
// Prints the report (text, or JSON with --json) unless -o is given without --json; -o writes the
// character (the loaded one, or the default) as GLB. Exit 0 ok, 1 bad file (diagnostic
// `FILE:1:1: error: message [CODE]` on err), 2 usage.

#include <ostream>
#include <string>
#include <vector>

namespace anima::character {

int runCharacterCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace anima::character
