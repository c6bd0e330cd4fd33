#pragma once
// Helpers of the server tests: feedback lines with their times taken out, the clock offset to
// the server, pose frame fields.

#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "server/ws_client.h"

namespace anima::test {

inline constexpr double kFrame = 1.0 / 30.0;  // the server's default frame
// Scheduling jitter allowed on a shared two-core machine, on top of one frame: a bound against
// lines held back, generous because the machines are shared (more under the sanitizers).
#ifdef ANIMA_SANITIZED
inline constexpr double kJitter = 0.5;
#else
inline constexpr double kJitter = 0.25;
#endif

inline double secondsNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

inline std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

inline std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l))
    if (!l.empty()) v.push_back(l);
  return v;
}

// The line with its time attributes (time, globalTime, globalStart, globalEnd) removed.
inline std::string stripTimes(const std::string& line) {
  static const std::regex times(R"re( (time|globalTime|globalStart|globalEnd)="[^"]*")re");
  return std::regex_replace(line, times, "");
}

inline std::vector<double> timesOf(const std::string& line) {
  static const std::regex times(R"re( (?:time|globalTime|globalStart|globalEnd)="([^"]*)")re");
  std::vector<double> v;
  for (auto it = std::sregex_iterator(line.begin(), line.end(), times); it != std::sregex_iterator(); ++it)
    v.push_back(std::stod((*it)[1].str()));
  return v;
}

// When a progress line is due (its globalTime); NaN for predictions and warnings.
inline double dueTime(const std::string& line) {
  if (line.rfind("<blockProgress", 0) != 0 && line.rfind("<syncPointProgress", 0) != 0) return NAN;
  static const std::regex global(R"re( globalTime="([^"]*)")re");
  std::smatch m;
  return std::regex_search(line, m, global) ? std::stod(m[1].str()) : NAN;
}

// Server clock minus the local steady clock, from the quickest of a few pings.
inline double clockOffset(WsClient& c) {
  double best_rtt = 1e9, offset = 0.0;
  for (int i = 0; i < 5; ++i) {
    const double c0 = secondsNow();
    if (!c.sendText("{\"ping\":" + std::to_string(i) + "}")) break;
    auto pong = c.readJson("pong");
    const double c1 = secondsNow();
    if (!pong) break;
    if (c1 - c0 < best_rtt) {
      best_rtt = c1 - c0;
      offset = (*pong)["time"].get<double>() - (c0 + c1) / 2;
    }
  }
  return offset;
}

// The server is up (its stderr shown when not) and `c` is connected past its hello.
inline void requireStarted(const ServerProcess& server) { REQUIRE_MESSAGE(server.port() > 0, server.stderrText()); }
inline void connectPastHello(WsClient& c, const ServerProcess& server) {
  REQUIRE(c.connect(server.port()));
  REQUIRE(c.readJson("hello"));
}

struct TimedLine {
  std::string line;
  double received_s = 0.0;  // on the server's clock
};

// Reads feedback until every block in `blocks` has ended (JSON and binary frames skipped).
inline bool readUntilEnded(WsClient& c, const std::vector<std::string>& blocks, double offset,
                           std::vector<TimedLine>& out, std::chrono::milliseconds timeout = 30000ms) {
  std::set<std::string> open(blocks.begin(), blocks.end());
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!open.empty()) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    Frame f = c.read(left);
    if (!f.ok) return false;
    if (f.binary || f.data.empty() || f.data[0] != '<') continue;
    out.push_back({f.data, secondsNow() + offset});
    for (auto it = open.begin(); it != open.end(); ++it) {
      if (f.data.rfind("<blockProgress", 0) == 0 && f.data.find("id=\"" + *it + ":end\"") != std::string::npos) {
        open.erase(it);
        break;
      }
    }
  }
  return true;
}

}  // namespace anima::test
