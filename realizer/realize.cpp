#include "realizer/realize.h"

#include <algorithm>
#include <cmath>

#include "realizer/frame/body_frame.h"

namespace anima::realizer {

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

  const character::Rig rig = character::buildRig(character);
  BodyOptions bopt;
  bopt.fps = fps;
  bopt.idle = options.idle;
  bopt.seed = options.seed;
  BodyFrame body(rig, lexicon, bopt);
  std::vector<Program> mine;
  for (const Program& p : run.programs)
    if (p.character == 0) mine.push_back(p);
  body.setPrograms(std::move(mine));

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
  for (size_t m = 0; m < character.meshes.size(); ++m) {
    const auto& mesh = character.meshes[m];
    if (mesh.target_names.empty()) continue;
    character::MeshWeightTrack track;
    track.mesh = static_cast<int>(m);
    track.weights.reserve(frames * mesh.target_names.size());
    anim.morphs.push_back(std::move(track));
  }

  std::vector<body::Transform> local(rig.skeleton.rest_local.size());
  for (size_t f = 0; f < frames; ++f) {
    const double t = static_cast<double>(f) / fps;
    body.frame(t);
    character::toLocal(rig, body.pose(), local);
    for (int j : anim.joints) anim.rotations.push_back(local[static_cast<size_t>(j)].rotation);
    if (anim.translation_joint >= 0) anim.translations.push_back(local[static_cast<size_t>(anim.translation_joint)].translation);
    for (auto& track : anim.morphs) {
      const auto& mesh = character.meshes[static_cast<size_t>(track.mesh)];
      for (size_t k = 0; k < mesh.target_names.size(); ++k)
        track.weights.push_back(k < mesh.default_weights.size() ? mesh.default_weights[k] : 0.0f);
    }
    if (options.progress && (f % 64 == 0 || f + 1 == frames)) options.progress(static_cast<double>(f + 1) / static_cast<double>(frames), options.progress_user);
  }
  return out;
}

}  // namespace anima::realizer
