#pragma once
// Test helper for the FML, VHML and MPML reader tests: reads a file and evaluates a block's
// timing with a deliberately simple model, so that the readers' bindings and constraints are
// checked without the scheduler. Speech lasts word_s per word, with each marker at
// word_index * word_s; any other behaviour lasts default_s unless bound. Every point is as early
// as its bindings and After constraints allow (fixpoint iteration); a Before constraint caps an
// end. The real solver (scheduler/) is checked through `anima schedule`.

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "markup/reader.h"

namespace anima::markup::testing {

inline std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline Document readConformance(const std::string& rel, Diagnostics& diags, ReadOptions options = {}) {
  std::string path = std::string(ANIMA_TEST_DATA) + "/conformance/" + rel;
  std::string bytes = readFile(path);
  REQUIRE_MESSAGE(!bytes.empty(), path);
  options.file = rel;
  return readDocument(bytes, options, diags);
}

inline Document readText(std::string_view text, Diagnostics& diags, ReadOptions options = {}) {
  options.file = "test";
  return readDocument(text, options, diags);
}

inline size_t wordCount(std::string_view text) {
  size_t n = 0;
  bool in = false;
  for (char c : text) {
    bool sp = c == ' ' || c == '\n' || c == '\t';
    if (!sp && !in) ++n;
    in = !sp;
  }
  return n;
}

class Timing {
 public:
  explicit Timing(const Block& block, double word_s = 0.3, double default_s = 1.0)
      : block_(block), word_s_(word_s), default_s_(default_s) {
    for (int round = 0; round < 500; ++round)
      if (!step()) return;
    FAIL("timing did not converge");
  }
  double at(const std::string& behavior, const std::string& sync = "start") const {
    auto b = t_.find(behavior);
    REQUIRE_MESSAGE(b != t_.end(), "no behaviour " << behavior);
    auto s = b->second.find(sync);
    REQUIRE_MESSAGE(s != b->second.end(), "no sync " << behavior << ":" << sync);
    return s->second;
  }
  double end(const std::string& behavior) const { return at(behavior, "end"); }
  double blockEnd() const {
    double e = 0;
    for (const auto& [id, m] : t_)
      for (const auto& [k, v] : m) e = std::max(e, v);
    return e;
  }
  double speechDuration(std::string_view text) const { return static_cast<double>(wordCount(text)) * word_s_; }

 private:
  double value(const SyncRef& r) const {
    if (r.isBlockStart()) return r.offset_s;
    auto b = t_.find(r.behavior);
    if (b == t_.end()) return r.offset_s;
    auto s = b->second.find(r.syncKey());
    return (s == b->second.end() ? 0.0 : s->second) + r.offset_s;
  }
  bool set(const std::string& b, const std::string& s, double v) {
    double& slot = t_[b][s];
    bool changed = std::abs(slot - v) > 1e-12 || !seen_[b + ":" + s];
    seen_[b + ":" + s] = true;
    slot = v;
    return changed;
  }
  bool step() {
    bool changed = false;
    for (const auto& b : block_.behaviors) {
      double start = 0.0;
      bool bound = false;
      for (const auto& s : b.syncs)
        if (s.sync == "start") { start = value(s.ref); bound = true; }
      if (!bound)
        for (const auto& c : block_.constraints)
          if (c.kind == ConstraintKind::After)
            for (const auto& term : c.terms)
              if (term.behavior == b.id && term.sync == "start") start = std::max(start, value(c.ref) - term.offset_s);
      changed |= set(b.id, "start", start);
      double end = b.type == BehaviorType::Speech ? start + static_cast<double>(wordCount(b.text)) * word_s_
                                                  : start + default_s_;
      for (const auto& m : b.markers)
        changed |= set(b.id, m.id, start + static_cast<double>(m.word_index) * word_s_);
      for (const auto& s : b.syncs) {
        if (s.sync == "start") continue;
        if (s.sync == "end") end = value(s.ref);
        else changed |= set(b.id, s.sync, value(s.ref));
      }
      for (const auto& c : block_.constraints)
        if (c.kind == ConstraintKind::Before)
          for (const auto& term : c.terms)
            if (term.behavior == b.id && term.sync == "end") end = std::min(end, value(c.ref) - term.offset_s);
      changed |= set(b.id, "end", end);
    }
    return changed;
  }

  const Block& block_;
  double word_s_, default_s_;
  std::map<std::string, std::map<std::string, double>> t_;
  std::map<std::string, bool> seen_;
};

inline const Behavior* behaviorAtLine(const Block& block, uint32_t line, BehaviorType type, int nth = 0) {
  for (const auto& b : block.behaviors)
    if (b.pos.line == line && b.type == type && nth-- == 0) return &b;
  return nullptr;
}

inline bool hasDiag(const Diagnostics& d, Severity sev, uint32_t line, uint32_t column, std::string_view code = {}) {
  for (const auto& x : d.items())
    if (x.severity == sev && x.pos.line == line && x.pos.column == column && (code.empty() || x.code == code))
      return true;
  return false;
}

inline std::string dump(const Diagnostics& d) {
  std::string s;
  for (const auto& x : d.items()) s += formatDiagnostic(x) + "\n";
  return s;
}

}  // namespace anima::markup::testing

// ---- through the CLI (`anima schedule`), with the real scheduler ----
namespace anima::markup::testing {

struct CliRun {
  int status = -1;
  nlohmann::json plan;  // stdout parsed, or null
};

// Runs `anima schedule ARGS` (ARGS already quoted as needed), in the conformance folder.
inline CliRun schedule(const std::string& args) {
  std::string cmd = "cd '" + std::string(ANIMA_TEST_DATA) + "/conformance' && '" + ANIMA_CLI +
                    "' schedule " + args + " 2>/dev/null";
  CliRun run;
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p);
  std::string out;
  std::array<char, 4096> buf{};
  size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  int rc = pclose(p);
  run.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  run.plan = nlohmann::json::parse(out, nullptr, false);
  if (run.plan.is_discarded()) run.plan = nullptr;
  return run;
}

// The behaviour of a plan's block produced by source line `line` (nth of that type).
inline const nlohmann::json* planned(const nlohmann::json& block, int line, std::string_view type, int nth = 0) {
  for (const auto& b : block["behaviors"])
    if (b["line"] == line && b["type"] == type && nth-- == 0) return &b;
  return nullptr;
}

inline double syncAt(const nlohmann::json& behavior, const char* sync) {
  REQUIRE_MESSAGE(behavior["sync"].contains(sync), behavior.dump());
  return behavior["sync"][sync].get<double>();
}

// Diagnostics of a plan as "line:col:severity:code" strings, in order.
inline std::vector<std::string> planDiagnostics(const nlohmann::json& plan) {
  std::vector<std::string> out;
  for (const auto& d : plan["diagnostics"])
    out.push_back(std::to_string(d["line"].get<int>()) + ":" + std::to_string(d["column"].get<int>()) + ":" +
                  d["severity"].get<std::string>());
  return out;
}

}  // namespace anima::markup::testing
