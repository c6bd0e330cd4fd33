// `anima schedule FILE[@T]...`: the solved plan as JSON on stdout (DESIGN.md, Schedule JSON).
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "cli/run_session.h"
#include "realizer/schedule_json.h"

namespace anima::cli {

void addScheduleCommand(CLI::App& app, int& exit_status) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* command = app.add_subcommand("schedule", "the solved plan as JSON on stdout");
  addRunOptions(*command, *options);
  command->callback([options, &exit_status] {
    auto session = runSession(*options);
    if (!session) {
      exit_status = 1;
      return;
    }
    const realizer::SessionResult result = session->finish();
    printDiagnostics(result);
    std::cout << realizer::scheduleJson(*session);  // the finished run: nothing left to plan
    exit_status = result.hasErrors() ? 1 : 0;
  });
}

}  // namespace anima::cli
