#include "realizer/realize.h"

#include <algorithm>
#include <cmath>

#include "face/blinks.h"
#include "face/visemes.h"
#include "realizer/frame/character_frame.h"

namespace anima::realizer {

CharacterPlan planCharacter(const CompiledRun& run, int character, double duration_s, bool idle, uint64_t seed) {
  CharacterPlan plan;
  std::vector<double> gaze_shifts;
  for (const Program& p : run.programs) {
    if (p.character != character) continue;
    plan.programs.push_back(p);
    if (p.kind == ProgramKind::Gaze || p.kind == ProgramKind::GazeShift) gaze_shifts.push_back(p.t.start_s);
  }
  FacePlan& face = plan.face;
  for (const FaceItem& f : run.faces)
    if (f.character == character) face.programs.push_back(f.program);
  std::vector<face::VisemeKey> keys;
  for (const SpeechProgram& sp : run.speeches) {
    if (sp.character != character) continue;
    keys.clear();
    face::visemesFromText(sp.text, sp.word_starts_s, sp.end_s, keys);
    for (const auto& k : keys) {
      if (k.start_s >= sp.cut_s) break;
      face::VisemeKey kk = k;
      kk.end_s = std::min(kk.end_s, sp.cut_s);
      face.visemes.push_back(kk);
    }
  }
  std::stable_sort(face.visemes.begin(), face.visemes.end(), [](const face::VisemeKey& a, const face::VisemeKey& b) { return a.start_s < b.start_s; });
  // Overlapping speeches of one character: a later key starts no earlier than the previous ends.
  for (size_t i = 1; i < face.visemes.size(); ++i)
    face.visemes[i].start_s = std::max(face.visemes[i].start_s, face.visemes[i - 1].start_s);
  std::sort(gaze_shifts.begin(), gaze_shifts.end());
  if (idle) face::planBlinks(duration_s, seed, gaze_shifts, face.blinks);
  return plan;
}

Realized realize(const std::vector<scheduler::BlockPlan>& plans, const character::Character& character,
                 const RealizeOptions& options, markup::Diagnostics& diagnostics) {
  Realized out;
  const GestureLexicon& lexicon = options.lexicon ? *options.lexicon : GestureLexicon::builtIn();
  CompileOptions copt;
  copt.scene = options.scene;
  copt.lexicon = &lexicon;
  CompiledRun run = compileRun(plans, copt, diagnostics);
  out.realized = run.realized;
  out.characters = run.characters;

  double end_s = run.end_s;
  for (const auto& p : plans)
    if (scheduler::started(p)) end_s = std::max(end_s, p.end_s);
  // Settle: the last retraction and the filter come to rest.
  end_s += 0.5;
  if (end_s > options.max_duration_s) {
    diagnostics.report(markup::Severity::Warning, markup::BmlWarning::None, "DURATION_CAPPED", "", {},
                       "the run lasts " + std::to_string(end_s) + " s; realized up to " +
                           std::to_string(options.max_duration_s) + " s");
    end_s = options.max_duration_s;
  }
  const double fps = options.fps > 0 ? options.fps : 30.0;
  const auto frames = static_cast<size_t>(std::floor(end_s * fps)) + 1;
  out.duration_s = static_cast<double>(frames - 1) / fps;

  BodyOptions bopt;
  bopt.fps = fps;
  bopt.idle = options.idle;
  bopt.seed = options.seed;
  CharacterFrame cf(character, lexicon, bopt);
  const character::Rig& rig = cf.rig();
  CharacterPlan plan = planCharacter(run, 0, out.duration_s, options.idle, options.seed);
  for (const auto& k : plan.face.visemes)
    if (k.viseme != face::Viseme::sil) out.visemes.push_back({k.start_s, std::string(face::visemeShortName(face::index(k.viseme)))});
  cf.setPlan(std::move(plan.programs), std::move(plan.face));

  character::Animation& anim = out.animation;
  anim.fps = fps;
  anim.frames = frames;
  out.humanoid_joints.assign(character::kHumanBoneCount, -1);
  for (int b = 0; b < character::kHumanBoneCount; ++b) {
    const int j = rig.bone[static_cast<size_t>(b)];
    if (j < 0) continue;
    out.humanoid_joints[static_cast<size_t>(b)] = static_cast<int>(anim.joints.size());
    anim.joints.push_back(j);
  }
  anim.translation_joint = rig.joint(character::HumanBone::hips);
  anim.rotations.reserve(frames * anim.joints.size());
  if (anim.translation_joint >= 0) anim.translations.reserve(frames);
  for (const auto& [mesh, first] : cf.meshOffsets()) {
    character::MeshWeightTrack track;
    track.mesh = mesh;
    track.weights.reserve(frames * character.meshes[static_cast<size_t>(mesh)].target_names.size());
    anim.morphs.push_back(std::move(track));
  }

  std::vector<body::Transform> local(rig.skeleton.rest_local.size());
  for (size_t f = 0; f < frames; ++f) {
    const double t = static_cast<double>(f) / fps;
    cf.frame(t);
    character::toLocal(rig, cf.pose(), local);
    for (int j : anim.joints) anim.rotations.push_back(local[static_cast<size_t>(j)].rotation);
    if (anim.translation_joint >= 0) anim.translations.push_back(local[static_cast<size_t>(anim.translation_joint)].translation);
    const std::span<const float> weights = cf.morphWeights();
    for (size_t m = 0; m < anim.morphs.size(); ++m) {
      const uint32_t first = cf.meshOffsets()[m].second;
      const size_t n = character.meshes[static_cast<size_t>(anim.morphs[m].mesh)].target_names.size();
      anim.morphs[m].weights.insert(anim.morphs[m].weights.end(), weights.begin() + first, weights.begin() + first + static_cast<long>(n));
    }
    if (options.progress && (f % 64 == 0 || f + 1 == frames)) options.progress(static_cast<double>(f + 1) / static_cast<double>(frames), options.progress_user);
  }
  if (const auto missing = cf.missingChannels(); !missing.empty()) {
    std::string names;
    for (uint16_t c : missing) {
      if (!names.empty()) names += ", ";
      names += c < face::kArkitCount ? std::string(face::arkitName(c)) : std::string(face::visemeName(c - face::kArkitCount));
    }
    diagnostics.report(markup::Severity::Warning, markup::BmlWarning::None, "CHARACTER_LACKS_CHANNEL", "", {},
                       "the character has no morph target or bone for " + names + "; skipped");
  }
  return out;
}

}  // namespace anima::realizer
