#pragma once
// Runs the `anima` executable and reads what it prints: feedback lines and schedule JSON.

#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace anima::test {

struct RunResult {
  int status = -1;
  std::string out, err;
};

inline std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs `anima ARGS` with the working directory set to dir (relative file names stay short).
inline RunResult runAnima(const std::string& args, const std::string& dir = ANIMA_TEST_DATA) {
  static int counter = 0;
  std::string err_path = std::string(ANIMA_BINARY_DIR) + "/anima_test_stderr_" + std::to_string(::getpid()) + "_" +
                         std::to_string(counter++) + ".txt";
  std::string cmd = "cd '" + dir + "' && '" + ANIMA_CLI + "' " + args + " 2>'" + err_path + "'";
  RunResult r;
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  int rc = pclose(p);
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.err = readAll(err_path);
  std::filesystem::remove(err_path);
  return r;
}

struct Feedback {
  std::string element, id, type, text;
  double time = NAN, global = NAN;
};

inline std::string attrOf(const std::string& line, const std::string& name) {
  std::string key = " " + name + "=\"";
  size_t p = line.find(key);
  if (p == std::string::npos) return {};
  p += key.size();
  size_t e = line.find('"', p);
  return line.substr(p, e - p);
}

inline std::vector<Feedback> parseFeedback(const std::string& out) {
  std::vector<Feedback> v;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    Feedback f;
    size_t sp = line.find_first_of(" />", 1);
    f.element = line.substr(1, sp - 1);
    f.id = attrOf(line, "id");
    f.type = attrOf(line, "type");
    std::string t = attrOf(line, "time"), g = attrOf(line, "globalTime");
    if (!t.empty()) f.time = std::stod(t);
    if (!g.empty()) f.global = std::stod(g);
    v.push_back(f);
  }
  return v;
}

// The feedback of one `anima perform` run, with the checks of bml/EXPECTATIONS.md §1.
struct Run {
  RunResult result;
  std::vector<Feedback> fb;

  explicit Run(const std::string& args, const std::string& dir = ANIMA_TEST_DATA) : result(runAnima(args, dir)) {
    fb = parseFeedback(result.out);
  }
  const Feedback* sync(const std::string& id) const {
    for (const auto& f : fb)
      if (f.element == "syncPointProgress" && f.id == id) return &f;
    return nullptr;
  }
  double time(const std::string& id) const {
    const Feedback* f = sync(id);
    return f ? f->time : NAN;
  }
  double global(const std::string& id) const {
    const Feedback* f = sync(id);
    return f ? f->global : NAN;
  }
  double blockTime(const std::string& id) const {
    for (const auto& f : fb)
      if (f.element == "blockProgress" && f.id == id) return f.global;
    return NAN;
  }
  std::vector<std::string> blocks(const std::string& suffix) const {
    std::vector<std::string> v;
    for (const auto& f : fb)
      if (f.element == "blockProgress" && f.id.size() > suffix.size() &&
          f.id.compare(f.id.size() - suffix.size(), suffix.size(), suffix) == 0)
        v.push_back(f.id.substr(0, f.id.size() - suffix.size()));
    return v;
  }
  int warnings() const {
    int n = 0;
    for (const auto& f : fb) n += f.element == "warningFeedback";
    return n;
  }
  std::vector<const Feedback*> warningList() const {
    std::vector<const Feedback*> v;
    for (const auto& f : fb)
      if (f.element == "warningFeedback") v.push_back(&f);
    return v;
  }
  bool noDupes() const {
    std::map<std::string, int> seen;
    for (const auto& f : fb)
      if (f.element == "syncPointProgress" || f.element == "blockProgress")
        if (++seen[f.id] > 1) return false;
    return true;
  }
  // The sync ids appear among beh's syncPointProgress lines in this order.
  bool ordered(const std::string& beh, const std::vector<std::string>& syncs) const {
    size_t k = 0;
    for (const auto& f : fb) {
      if (f.element != "syncPointProgress" || k >= syncs.size()) continue;
      if (f.id == beh + ":" + syncs[k]) ++k;
    }
    return k == syncs.size();
  }
  bool hasAnyOf(const std::string& beh) const {
    for (const auto& f : fb)
      if (f.element == "syncPointProgress" && f.id.rfind(beh + ":", 0) == 0) return true;
    return false;
  }
};

inline const std::vector<std::string> kGesturePoints = {"start", "ready", "strokeStart", "stroke", "strokeEnd", "relax", "end"};
inline const std::vector<std::string> kGazePoints = {"start", "ready", "relax", "end"};
inline const std::vector<std::string> kFacePoints = {"start", "attackPeak", "relax", "end"};
inline const std::vector<std::string> kStartEnd = {"start", "end"};

inline bool near(double a, double b, double tol) { return std::isfinite(a) && std::fabs(a - b) <= tol; }

inline nlohmann::json scheduleOf(const std::string& args, int* status = nullptr, std::string* err = nullptr,
                                 const std::string& dir = ANIMA_TEST_DATA) {
  RunResult r = runAnima("schedule " + args, dir);
  if (status) *status = r.status;
  if (err) *err = r.err;
  auto j = nlohmann::json::parse(r.out, nullptr, false);
  REQUIRE_MESSAGE(!j.is_discarded(), "schedule output is not JSON: " << r.out << r.err);
  return j;
}

// Realizer-clock time of beh:sync in a schedule; NaN when absent.
inline double at(const nlohmann::json& schedule, const std::string& beh, const std::string& sync,
                 const std::string& block = "") {
  for (const auto& b : schedule["blocks"]) {
    if (!block.empty() && b["id"] != block) continue;
    for (const auto& x : b["behaviors"])
      if (x["id"] == beh && x["sync"].contains(sync)) return x["sync"][sync].get<double>();
  }
  return NAN;
}

}  // namespace anima::test
