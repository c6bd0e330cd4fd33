#include "cli/run_session.h"

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "markup/diagnostics.h"

namespace anima::cli {

std::optional<realizer::Session> runSession(const RunOptions& args) {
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

void printDiagnostics(const realizer::SessionResult& result) {
  for (const auto& issue : result.issues) std::cerr << markup::formatDiagnostic(issue.diagnostic) << '\n';
}

}  // namespace anima::cli
