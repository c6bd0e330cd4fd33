#pragma once
// The session every markup subcommand runs: read each file, submit it, report the diagnostics.

#include <optional>

#include "cli/options.h"
#include "realizer/session.h"

namespace anima::cli {

// Submits every file in time order (stable: command-line order for equal times). nullopt when
// the scene cannot be loaded (already reported on stderr).
std::optional<realizer::Session> runSession(const RunOptions& options);

// Every issue of the run on stderr, one `FILE:LINE:COL: severity: message [CODE]` a line.
void printDiagnostics(const realizer::SessionResult& result);

}  // namespace anima::cli
