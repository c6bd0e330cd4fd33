#include "cli/args.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

namespace anima::cli {
namespace {

std::optional<double> parseTime(std::string_view s) {
  if (s.empty()) return std::nullopt;
  double v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v) || v < 0) return std::nullopt;
  return v;
}

}  // namespace

std::optional<RunArgs> parseRunArgs(const std::vector<std::string>& args, bool allow_time,
                                    const std::vector<std::string>& allowed_flags) {
  RunArgs out;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--scene" || a == "--event") {
      if (i + 1 >= args.size()) {
        std::cerr << "anima: " << a << " needs a value\n";
        return std::nullopt;
      }
      const std::string& v = args[++i];
      if (a == "--scene") {
        out.scene_path = v;
        continue;
      }
      size_t eq = v.find('='), at = v.rfind('@');
      markup::ExternalEvent ev;
      if (eq == std::string::npos || eq == 0) {
        std::cerr << "anima: --event wants NAME=VALUE@T, got '" << v << "'\n";
        return std::nullopt;
      }
      ev.name = v.substr(0, eq);
      if (at != std::string::npos && at > eq) {
        auto t = parseTime(std::string_view(v).substr(at + 1));
        if (!t) {
          std::cerr << "anima: --event time must be a non-negative number of seconds in '" << v << "'\n";
          return std::nullopt;
        }
        ev.time_s = *t;
        ev.value = v.substr(eq + 1, at - eq - 1);
      } else {
        ev.value = v.substr(eq + 1);
      }
      out.events.push_back(std::move(ev));
    } else if (a == "--realtime" || a == "--json") {
      bool allowed = false;
      for (const auto& f : allowed_flags) allowed = allowed || f == a;
      if (!allowed) {
        std::cerr << "anima: unknown option " << a << "\n";
        return std::nullopt;
      }
      (a == "--realtime" ? out.realtime : out.json) = true;
    } else if (a.size() > 1 && a[0] == '-' && a != "-") {
      std::cerr << "anima: unknown option " << a << "\n";
      return std::nullopt;
    } else {
      Submission s{a, 0.0};
      size_t at = a.rfind('@');
      if (allow_time && at != std::string::npos && at + 1 < a.size()) {
        if (auto t = parseTime(std::string_view(a).substr(at + 1))) {
          s.path = a.substr(0, at);
          s.time_s = *t;
        }
      }
      out.files.push_back(std::move(s));
    }
  }
  if (out.files.empty()) {
    std::cerr << "anima: no input files\n";
    return std::nullopt;
  }
  return out;
}

std::optional<std::string> readFile(const std::string& path) {
  if (path == "-") {
    std::ostringstream ss;
    ss << std::cin.rdbuf();
    return ss.str();
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return std::nullopt;
  return data;
}

std::optional<scheduler::Scene> loadScene(const std::optional<std::string>& path) {
  scheduler::Scene scene = scheduler::defaultScene();
  if (!path) return scene;
  auto text = readFile(*path);
  if (!text) {
    std::cerr << *path << ":1:1: error: cannot read scene file [IO_ERROR]\n";
    return std::nullopt;
  }
  nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("targets") || !j["targets"].is_object()) {
    std::cerr << *path << ":1:1: error: a scene is {\"targets\":{\"name\":[x,y,z],...}} [SCENE_INVALID]\n";
    return std::nullopt;
  }
  for (const auto& [name, v] : j["targets"].items()) {
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number()) {
      std::cerr << *path << ":1:1: error: target '" << name << "' must be [x,y,z] in metres [SCENE_INVALID]\n";
      return std::nullopt;
    }
    scene.targets[name] = {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
  }
  return scene;
}

}  // namespace anima::cli
