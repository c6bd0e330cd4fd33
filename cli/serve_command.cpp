// `anima serve`: the live protocol of docs/SERVER.md on 127.0.0.1 (WebSocket and HTTP), or as
// JSON lines on standard input and output with --stdio.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "cli/options.h"
#include "server/server.h"

namespace anima::cli {
namespace {

struct ServeCommandOptions {
  server::ServeOptions serve;
  RunOptions run;  // --tts, --voice, --scene (the shared spellings)
  bool stdio = false;
};

int serve(ServeCommandOptions& o) {
  o.serve.realizer.tts = o.run.tts;
  o.serve.realizer.voices = o.run.voices;
  o.serve.realizer.scene_path = o.run.scene_path.value_or("");
  if (o.stdio) return server::serveStdio(o.serve, std::cin, std::cout, std::cerr);
  return server::serveWebSocket(o.serve);
}

}  // namespace

void addServeCommand(CLI::App& app, int& exit_status) {
  auto o = std::make_shared<ServeCommandOptions>();
  CLI::App* command =
      app.add_subcommand("serve", "the live protocol on 127.0.0.1 (docs/SERVER.md): markup in, feedback and poses out");
  command->add_option("--port", o->serve.port, "the TCP port (default 7430; 0: any free one, printed)")
      ->check(CLI::Range(0, 65535));
  command
      ->add_option("-c", o->serve.realizer.character_path,
                   "the character (glTF/GLB/VRM); the embedded default without it")
      ->type_name("CHAR.glb");
  command->add_flag("--stdio", o->stdio, "the protocol as JSON lines on standard input and output");
  command->add_option("--fps", o->serve.realizer.fps, "frames per second of the motion and of pose frames")
      ->check(CLI::Range(1.0, 240.0));
  command->add_flag(
      "--no-idle", [o](std::int64_t) { o->serve.realizer.idle = false; },
      "no breathing, blinks, saccades, drift or weight shift");
  command->add_option("--seed", o->serve.realizer.seed, "the idle layer's pseudo-random choices (default 1)");
  command
      ->add_option("--character", o->serve.realizer.characters, "a character id on stage from the start (repeatable)")
      ->type_name("ID")
      ->allow_extra_args(false);
  addSceneOption(*command, o->run.scene_path);
  addSpeechOptions(*command, o->run);
  command->callback([o, &exit_status] { exit_status = serve(*o); });
}

}  // namespace anima::cli
