// `anima perform FILE[@T]... [--realtime]`: BML feedback, one XML element per line, on stdout.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "cli/run_session.h"
#include "realizer/clock.h"

namespace anima::cli {
namespace {

struct PerformOptions {
  RunOptions run;
  bool realtime = false;  // wall clock instead of the virtual one
};

int perform(const PerformOptions& options) {
  auto session = runSession(options.run);
  if (!session) return 1;
  const realizer::SessionResult result = session->finish();
  printDiagnostics(result);
  std::cerr.flush();
  const std::vector<realizer::FeedbackEvent>& events = result.feedback;
  const realizer::WallClock clock;
  for (const auto& e : events) {
    if (options.realtime) clock.waitUntil(e.time_s);
    std::cout << e.line << '\n';
    if (options.realtime) std::cout.flush();
  }
  return result.hasErrors() ? 1 : 0;
}

}  // namespace

void addPerformCommand(CLI::App& app, int& exit_status) {
  auto options = std::make_shared<PerformOptions>();
  CLI::App* command = app.add_subcommand("perform", "BML feedback, one XML element per line");
  addRunOptions(*command, options->run);
  command->add_flag("--realtime", options->realtime, "run on the wall clock, as a live character would");
  command->callback([options, &exit_status] { exit_status = perform(*options); });
}

}  // namespace anima::cli
