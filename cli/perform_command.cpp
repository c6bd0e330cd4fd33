// `anima perform FILE[@T]... [--realtime]`: BML feedback, one XML element per line, on stdout.
#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
#include <memory>
#include <thread>

#include "cli/commands.h"
#include "cli/run_session.h"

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
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& e : events) {
    if (options.realtime)
      std::this_thread::sleep_until(t0 + std::chrono::microseconds(static_cast<long long>(e.time_s * 1e6)));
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
