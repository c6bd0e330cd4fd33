// `anima realize`: plans in, an animated GLB (and timeline, BVH, feedback) out.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <unistd.h>

#include "character/bvh_writer.h"
#include "character/default_character.h"
#include "character/gltf_reader.h"
#include "character/gltf_writer.h"
#include "cli/args.h"
#include "cli/commands.h"
#include "realizer/outputs/timeline.h"
#include "realizer/realize.h"
#include "realizer/session.h"

namespace anima::cli {
namespace {

struct RealizeArgs {
  RunArgs run;
  std::string character_path;  // empty: the default character
  std::string out_path;
  double fps = 30.0;
  std::string timeline_path, bvh_path, feedback_path, lexicon_path;
  bool idle = true;
  uint64_t seed = 1;
};

void progressBar(double done, void*) {
  const int width = 30;
  const int n = static_cast<int>(done * width);
  std::fprintf(stderr, "\r[%.*s%*s] %3d%%", n, "##############################", width - n, "", static_cast<int>(done * 100));
  if (done >= 1.0) std::fputc('\n', stderr);
  std::fflush(stderr);
}

bool writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  return static_cast<bool>(out);
}

int realizeMain(const RealizeArgs& a) {
  auto scene = loadScene(a.run.scene_path);
  if (!scene) return 1;
  // The gesture lexicon: built-in, then the user's file over it.
  realizer::GestureLexicon lexicon = realizer::GestureLexicon::builtIn();
  if (!a.lexicon_path.empty()) {
    auto text = readFile(a.lexicon_path);
    if (!text) {
      std::cerr << a.lexicon_path << ":1:1: error: cannot read the lexicon file [IO_ERROR]\n";
      return 1;
    }
    if (auto error = lexicon.merge(*text)) {
      std::cerr << a.lexicon_path << ":1:1: error: " << *error << " [LEXICON_INVALID]\n";
      return 1;
    }
  }
  // The character.
  character::Character loaded;
  const character::Character* ch = &character::defaultCharacter();
  if (!a.character_path.empty()) {
    auto r = character::loadCharacter(a.character_path);
    if (!r) {
      std::cerr << character::formatError(a.character_path, r.error()) << '\n';
      return 1;
    }
    loaded = std::move(r.value());
    ch = &loaded;
  }

  realizer::SessionOptions options;
  options.scene = *scene;
  options.events = a.run.events;
  realizer::Session session(std::move(options));
  std::vector<Submission> files = a.run.files;
  std::stable_sort(files.begin(), files.end(), [](const Submission& x, const Submission& y) { return x.time_s < y.time_s; });
  for (const auto& f : files) {
    const std::string base = f.path == "-" ? std::string(".") : std::filesystem::path(f.path).parent_path().string();
    auto bytes = readFile(f.path);
    if (!bytes) session.submitUnreadable(f.path, f.time_s);
    else session.submit(*bytes, f.path, base, f.time_s);
  }
  for (const auto& issue : session.issues()) std::cerr << markup::formatDiagnostic(issue.diagnostic) << '\n';

  realizer::RealizeOptions ropt;
  ropt.fps = a.fps;
  ropt.idle = a.idle;
  ropt.seed = a.seed;
  ropt.lexicon = &lexicon;
  ropt.scene = &*scene;
  const bool tty = isatty(STDERR_FILENO) != 0;
  markup::Diagnostics realize_diagnostics;
  if (tty) {
    // Only runs longer than about a second get a bar: estimate from the planned end.
    double end = 0;
    for (const auto& p : session.plans()) end = std::max(end, p.end_s);
    if (end * a.fps > 3000) ropt.progress = progressBar;
  }
  realizer::Realized r = realizer::realize(session.plans(), *ch, ropt, realize_diagnostics);
  for (const auto& d : realize_diagnostics.items()) std::cerr << markup::formatDiagnostic(d) << '\n';

  std::vector<realizer::FeedbackEvent> feedback = session.feedback();
  for (const auto& d : realize_diagnostics.items()) {
    if (d.bml_type == markup::BmlWarning::None) continue;
    realizer::FeedbackEvent e;
    e.kind = realizer::FeedbackKind::Warning;
    e.line = realizer::warningLine(d.feedback_id, markup::bmlWarningName(d.bml_type), d.message, "anima");
    feedback.push_back(std::move(e));
  }

  const bool errors = session.hasErrors() || realize_diagnostics.hasErrors();
  if (r.realized == 0 && session.plans().empty()) {
    std::cerr << "anima: nothing to realize; no file written\n";
    return 1;
  }
  std::string out = a.out_path;
  if (out.empty()) {
    const std::string first = a.run.files.front().path;
    out = first == "-" ? std::string("realized.glb") : std::filesystem::path(first).replace_extension(".glb").string();
  }
  if (auto s = character::writeGlbFile(*ch, &r.animation, out); !s) {
    std::cerr << character::formatError(out, s.error()) << '\n';
    return 1;
  }
  if (!a.timeline_path.empty() && !writeText(a.timeline_path, realizer::timelineJson(r, *ch, feedback))) {
    std::cerr << a.timeline_path << ":1:1: error: cannot write the timeline [IO_ERROR]\n";
    return 1;
  }
  if (!a.bvh_path.empty()) {
    if (auto s = character::writeBvhFile(*ch, r.animation, a.bvh_path); !s) {
      std::cerr << character::formatError(a.bvh_path, s.error()) << '\n';
      return 1;
    }
  }
  if (!a.feedback_path.empty()) {
    std::string lines;
    for (const auto& e : feedback) lines += e.line + "\n";
    if (!writeText(a.feedback_path, lines)) {
      std::cerr << a.feedback_path << ":1:1: error: cannot write the feedback [IO_ERROR]\n";
      return 1;
    }
  }
  size_t warnings = realize_diagnostics.size();
  for (const auto& i : session.issues()) warnings += i.diagnostic.severity == markup::Severity::Warning ? 1 : 0;
  std::printf("%s: %.2f s, %zu frames at %g fps, %d behaviours realized, %zu warnings\n", out.c_str(), r.duration_s,
              r.animation.frames, a.fps, r.realized, warnings);
  return errors ? 1 : 0;
}

std::optional<double> number(const std::string& s) {
  try {
    size_t used = 0;
    double v = std::stod(s, &used);
    if (used != s.size()) return std::nullopt;
    return v;
  } catch (...) {
    return std::nullopt;
  }
}

}  // namespace

int runRealize(const std::vector<std::string>& argv) {
  RealizeArgs a;
  std::vector<std::string> rest;
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& s = argv[i];
    auto value = [&](std::string& into) {
      if (i + 1 >= argv.size()) return false;
      into = argv[++i];
      return true;
    };
    std::string v;
    if (s == "-c" || s == "--character") {
      if (!value(a.character_path)) return std::cerr << "anima: " << s << " needs a value\n", 2;
    } else if (s == "-o") {
      if (!value(a.out_path)) return std::cerr << "anima: -o needs a value\n", 2;
    } else if (s == "--timeline") {
      if (!value(a.timeline_path)) return std::cerr << "anima: --timeline needs a value\n", 2;
    } else if (s == "--bvh") {
      if (!value(a.bvh_path)) return std::cerr << "anima: --bvh needs a value\n", 2;
    } else if (s == "--feedback") {
      if (!value(a.feedback_path)) return std::cerr << "anima: --feedback needs a value\n", 2;
    } else if (s == "--lexicon") {
      if (!value(a.lexicon_path)) return std::cerr << "anima: --lexicon needs a value\n", 2;
    } else if (s == "--fps") {
      auto n = value(v) ? number(v) : std::nullopt;
      if (!n || *n < 1 || *n > 240) return std::cerr << "anima: --fps wants a number from 1 to 240\n", 2;
      a.fps = *n;
    } else if (s == "--seed") {
      auto n = value(v) ? number(v) : std::nullopt;
      if (!n || *n < 0 || *n != static_cast<double>(static_cast<uint64_t>(*n))) return std::cerr << "anima: --seed wants a non-negative integer\n", 2;
      a.seed = static_cast<uint64_t>(*n);
    } else if (s == "--no-idle") {
      a.idle = false;
    } else {
      rest.push_back(s);
    }
  }
  auto run = parseRunArgs(rest, true, {});
  if (!run) return 2;
  a.run = std::move(*run);
  return realizeMain(a);
}

}  // namespace anima::cli
