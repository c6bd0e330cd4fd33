// The `anima character` subcommand's logic (the CLI file only forwards to it).

#include "character/character_command.h"

#include "character/character_report.h"
#include "character/default_character.h"
#include "character/gltf_reader.h"
#include "character/gltf_writer.h"
#include "character/humanoid_mapping.h"

namespace anima::character {
namespace {

constexpr const char* kUsage =
    "usage: anima character CHAR.glb [--json] [--map MAP.json] [-o OUT.glb]\n"
    "       anima character --default [--json] [-o OUT.glb]\n";

int usage(std::ostream& err, const std::string& why) {
  err << "anima character: " << why << "\n" << kUsage;
  return 2;
}

}  // namespace

int runCharacterCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  bool json = false, use_default = false;
  std::string file, output, map;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--json") {
      json = true;
    } else if (a == "--default") {
      use_default = true;
    } else if (a == "-o" || a == "--output" || a == "--map") {
      if (i + 1 >= args.size()) return usage(err, a + " needs a file name");
      (a == "--map" ? map : output) = args[++i];
    } else if (a == "-h" || a == "--help") {
      out << kUsage;
      return 0;
    } else if (!a.empty() && a[0] == '-' && a != "-") {
      return usage(err, "unknown option " + a);
    } else if (file.empty()) {
      file = a;
    } else {
      return usage(err, "one character file at a time");
    }
  }
  if (use_default == !file.empty()) return usage(err, "give a character file or --default");
  if (use_default && !map.empty()) return usage(err, "--map applies to a character file");

  Character loaded;
  const Character* c = nullptr;
  if (use_default) {
    c = &defaultCharacter();
  } else {
    auto r = loadCharacter(file);
    if (!r) {
      err << formatError(file, r.error()) << "\n";
      return 1;
    }
    loaded = std::move(r.value());
    if (!map.empty()) {
      if (Status st = loadHumanoidMapping(loaded, map); !st) {
        err << formatError(map, st.error()) << "\n";
        return 1;
      }
    }
    c = &loaded;
  }
  if (!output.empty()) {
    if (Status st = writeGlbFile(*c, nullptr, output); !st) {
      err << formatError(output, st.error()) << "\n";
      return 1;
    }
  }
  if (json) {
    out << reportJson(makeReport(*c)) << "\n";
  } else if (output.empty()) {
    out << reportText(makeReport(*c));
  }
  return 0;
}

}  // namespace anima::character
