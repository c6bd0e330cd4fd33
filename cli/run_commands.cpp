// `anima check`, `anima schedule`, `anima perform`: read, plan, and report.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <thread>

#include "cli/args.h"
#include "cli/commands.h"
#include "markup/diagnostics.h"
#include "realizer/schedule_json.h"
#include "realizer/session.h"

namespace anima::cli {
namespace {

// Submits every file in time order (stable: command-line order for equal times).
std::optional<realizer::Session> runSession(const RunArgs& args) {
  auto scene = loadScene(args.scene_path);
  if (!scene) return std::nullopt;
  realizer::SessionOptions options;
  options.scene = std::move(*scene);
  options.events = args.events;
  std::optional<realizer::Session> session(std::in_place, std::move(options));
  std::vector<Submission> files = args.files;
  std::stable_sort(files.begin(), files.end(), [](const Submission& a, const Submission& b) { return a.time_s < b.time_s; });
  for (const auto& f : files) {
    std::string name = f.path == "-" ? std::string("-") : f.path;
    std::string base = f.path == "-" ? std::string(".") : std::filesystem::path(f.path).parent_path().string();
    auto bytes = readFile(f.path);
    if (!bytes) {
      session->submitUnreadable(name, f.time_s);
      continue;
    }
    session->submit(*bytes, name, base, f.time_s);
  }
  return session;
}

void printDiagnostics(const realizer::Session& s) {
  for (const auto& issue : s.issues()) std::cerr << markup::formatDiagnostic(issue.diagnostic) << '\n';
}

}  // namespace

int runCheck(const std::vector<std::string>& argv) {
  auto args = parseRunArgs(argv, true, {});
  if (!args) return 2;
  auto session = runSession(*args);
  if (!session) return 1;
  printDiagnostics(*session);
  return session->hasErrors() ? 1 : 0;
}

int runSchedule(const std::vector<std::string>& argv) {
  auto args = parseRunArgs(argv, true, {});
  if (!args) return 2;
  auto session = runSession(*args);
  if (!session) return 1;
  printDiagnostics(*session);
  std::cout << realizer::scheduleJson(*session);
  return session->hasErrors() ? 1 : 0;
}

int runPerform(const std::vector<std::string>& argv) {
  auto args = parseRunArgs(argv, true, {"--realtime"});
  if (!args) return 2;
  auto session = runSession(*args);
  if (!session) return 1;
  printDiagnostics(*session);
  std::cerr.flush();
  const auto events = session->feedback();
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& e : events) {
    if (args->realtime)
      std::this_thread::sleep_until(t0 + std::chrono::microseconds(static_cast<long long>(e.time_s * 1e6)));
    std::cout << e.line << '\n';
    if (args->realtime) std::cout.flush();
  }
  return session->hasErrors() ? 1 : 0;
}

}  // namespace anima::cli
