#pragma once
// `anima serve` (docs/SERVER.md): the stage over WebSocket and HTTP on 127.0.0.1, or over JSON
// lines on standard input and output. Boost.Beast stays inside server/.

#include <iosfwd>
#include <string>

#include "anima/anima.h"

namespace anima::server {

struct ServeOptions {
  RealizerConfig realizer;  // wall_clock is forced on
  int port = 7430;          // 0: any free port (the one chosen is printed)
};

// Serves until SIGINT or SIGTERM. Prints `anima: listening on http://127.0.0.1:PORT/` on standard
// error once the port is bound. Returns the exit status: 0 after a signal, 1 when the character,
// the scene or the port cannot be had.
int serveWebSocket(const ServeOptions& options);

// JSON lines on `in` and `out` until the end of input, then until every block has ended (or
// SIGINT/SIGTERM). Diagnostics go to `err` as `anima perform` prints them. Returns 0, or 1 when
// the stage cannot be set up.
int serveStdio(const ServeOptions& options, std::istream& in, std::ostream& out, std::ostream& err);

}  // namespace anima::server
