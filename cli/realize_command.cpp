// `anima realize`: plans in, an animated GLB (and timeline, BVH, feedback) out.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <memory>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <unistd.h>

#include "audio/mixer.h"
#include "audio/wav.h"
#include "character/bvh_writer.h"
#include "character/default_character.h"
#include "character/gltf_reader.h"
#include "character/gltf_writer.h"
#include "cli/commands.h"
#include "cli/run_session.h"
#include "realizer/outputs/timeline.h"
#include "realizer/realize.h"
#include "realizer/session.h"

namespace anima::cli {
namespace {

struct RealizeArgs {
  RunOptions run;
  std::string character_path;  // empty: the default character
  std::string out_path;
  double fps = 30.0;
  std::string timeline_path, bvh_path, feedback_path, lexicon_path, wav_path;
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

  std::shared_ptr<const speech::SynthesizedSpeechTiming> tts;
  std::shared_ptr<const speech::PrerecordedSpeechTiming> recorded;
  auto run_session = runSession(a.run, std::make_shared<realizer::LexemeResolver>(lexicon), &tts, &recorded);
  if (!run_session) return 1;
  const realizer::SessionResult session = run_session->finish();
  printDiagnostics(session);

  realizer::RealizeOptions ropt;
  ropt.fps = a.fps;
  ropt.idle = a.idle;
  ropt.seed = a.seed;
  ropt.lexicon = &lexicon;
  ropt.scene = &*scene;
  ropt.tts = tts.get();
  ropt.recorded = recorded.get();
  const bool tty = isatty(STDERR_FILENO) != 0;
  markup::Diagnostics realize_diagnostics;
  if (tty) {
    // Only runs longer than about a second get a bar: estimate from the planned end.
    double end = 0;
    for (const auto& p : session.plans) end = std::max(end, p.end_s);
    if (end * a.fps > 3000) ropt.progress = progressBar;
  }
  realizer::Realized r = realizer::realize(session.plans, *ch, ropt, realize_diagnostics);
  for (auto& d : realize_diagnostics.items()) {
    if (!d.file.empty()) continue;
    d.file = (d.code == "CHARACTER_LACKS_CHANNEL" || d.code == "CHARACTER_LACKS_BONE") && !a.character_path.empty() ? a.character_path : a.run.files.front().path;
    if (d.pos.line == 0) d.pos = {1, 1};
  }
  for (const auto& d : realize_diagnostics.items()) std::cerr << markup::formatDiagnostic(d) << '\n';

  std::vector<realizer::FeedbackEvent> feedback = session.feedback;
  for (const auto& d : realize_diagnostics.items()) {
    if (d.bml_type == markup::BmlWarning::None) continue;
    realizer::FeedbackEvent e;
    e.kind = realizer::FeedbackKind::Warning;
    e.line = realizer::warningLine(d.feedback_id, markup::bmlWarningName(d.bml_type), d.message, "anima");
    feedback.push_back(std::move(e));
  }

  const bool errors = session.hasErrors() || realize_diagnostics.hasErrors();
  if (r.realized == 0 && session.plans.empty()) {
    std::cerr << "anima: nothing to realize; no file written\n";
    return 1;
  }
  std::string out = a.out_path;
  if (out.empty()) {
    const std::string first = a.run.files.front().path;
    out = first == "-" ? std::string("realized.glb") : std::filesystem::path(first).replace_extension(".glb").string();
  }
  if (auto s = character::writeGlbFile(r.fileCharacter(*ch), &r.animation, out); !s) {
    std::cerr << character::formatError(out, s.error()) << '\n';
    return 1;
  }
  // The speech audio, aligned with clock 0: next to the GLB unless --wav says where.
  if (!r.audio.empty()) {
    std::vector<audio::MixInput> inputs;
    for (const auto& clip : r.audio) {
      audio::MixInput in;
      in.sample_rate_hz = clip.audio->sample_rate_hz;
      in.start_s = clip.start_s;
      size_t n = clip.audio->samples.size();
      if (clip.cut_s < realizer::kNever)
        n = std::min(n, static_cast<size_t>(std::max(0.0, clip.cut_s - clip.start_s) * in.sample_rate_hz));
      in.samples = std::span<const float>(clip.audio->samples.data(), n);
      inputs.push_back(in);
    }
    audio::MixOptions mo;
    mo.sample_rate_hz = 22050;
    mo.min_duration_s = r.duration_s;
    const audio::MixResult mixed = audio::mixSpeeches(inputs, mo);
    if (!mixed.warning.empty()) std::cerr << "anima: " << mixed.warning << '\n';
    const std::string wav = !a.wav_path.empty() ? a.wav_path : std::filesystem::path(out).replace_extension(".wav").string();
    if (auto error = audio::writeWav(wav, mixed.audio)) {
      std::cerr << wav << ":1:1: error: " << error->message << " [IO_ERROR]\n";
      return 1;
    }
  } else if (!a.wav_path.empty()) {
    std::cerr << a.run.files.front().path << ":1:1: warning: no speech audio (" << (a.run.tts == "text" ? "--tts text" : "nothing was said")
              << "); " << a.wav_path << " not written [NO_AUDIO]\n";
  }
  if (!a.timeline_path.empty() && !writeText(a.timeline_path, realizer::timelineJson(r, *ch, feedback))) {
    std::cerr << a.timeline_path << ":1:1: error: cannot write the timeline [IO_ERROR]\n";
    return 1;
  }
  if (!a.bvh_path.empty()) {
    if (auto s = character::writeBvhFile(r.fileCharacter(*ch), r.animation, a.bvh_path); !s) {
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
  for (const auto& i : session.issues) warnings += i.diagnostic.severity == markup::Severity::Warning ? 1 : 0;
  std::printf("%s: %.2f s, %zu frames at %g fps, %d behaviours realized, %zu warnings\n", out.c_str(), r.duration_s,
              r.animation.frames, a.fps, r.realized, warnings);
  return errors ? 1 : 0;
}

}  // namespace

void addRealizeCommand(CLI::App& app, int& exit_status) {
  auto a = std::make_shared<RealizeArgs>();
  CLI::App* command = app.add_subcommand("realize", "an animated GLB of the character doing what the markup says");
  addRunOptions(*command, a->run);
  command->add_option("-c,--character", a->character_path, "the character (glTF/VRM); the embedded default without it");
  command->add_option("-o,--output", a->out_path, "the GLB to write (default: the first input with .glb)");
  command->add_option("--fps", a->fps, "frames per second of the animation")->check(CLI::Range(1.0, 240.0));
  command->add_option("--timeline", a->timeline_path, "also write the timeline JSON here");
  command->add_option("--bvh", a->bvh_path, "also write the skeleton motion as BVH here");
  command->add_option("--feedback", a->feedback_path, "also write the BML feedback lines here");
  command->add_option("--wav", a->wav_path, "the speech audio (default: next to the GLB, when a voice spoke)");
  command->add_option("--lexicon", a->lexicon_path, "the user's gestures (JSON, the format of realizer/data/gestures.json), over the built-in ones");
  command->add_option("--seed", a->seed, "the idle layer's pseudo-random choices (default 1)");
  command->add_flag("--no-idle", [a](std::int64_t) { a->idle = false; }, "no breathing, saccades, drift or weight shift");
  command->callback([a, &exit_status] { exit_status = realizeMain(*a); });
}

}  // namespace anima::cli
