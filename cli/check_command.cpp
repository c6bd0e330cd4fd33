// `anima check FILE[@T]...`: parse, validate, schedule; diagnostics only.
#include <CLI/CLI.hpp>
#include <memory>

#include "cli/commands.h"
#include "cli/run_session.h"

namespace anima::cli {

void addCheckCommand(CLI::App& app, int& exit_status) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* command = app.add_subcommand("check", "parse, validate, schedule; diagnostics only");
  addRunOptions(*command, *options);
  command->callback([options, &exit_status] {
    auto session = runSession(*options);
    if (!session) {
      exit_status = 1;
      return;
    }
    const realizer::SessionResult result = session->finish();
    printDiagnostics(result);
    exit_status = result.hasErrors() ? 1 : 0;
  });
}

}  // namespace anima::cli
