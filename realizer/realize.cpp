#include "realizer/realize.h"

#include <algorithm>
#include <cmath>

#include "face/blinks.h"
#include "face/visemes.h"

namespace anima::realizer {

std::vector<Program> programsFor(const CompiledRun& run, int index, const glm::vec3& position_m) {
  std::vector<Program> out;
  for (const Program& p : run.programs) {
    if (p.character != index) continue;
    out.push_back(p);
    if (p.target_character < 0) out.back().target -= position_m;
  }
  return out;
}

FacePlan facePlanFor(const CompiledRun& run, int index, double duration_s, uint64_t seed, bool idle,
                     std::vector<VisemeEvent>* out_visemes, VisemeCache* cache) {
  FacePlan face;
  for (const FaceItem& f : run.faces)
    if (f.character == index) face.programs.push_back(f.program);
  std::vector<face::VisemeKey> keys;
  std::vector<face::TimedPhone> phones;
  for (const SpeechProgram& sp : run.speeches) {
    if (sp.character != index || sp.markup_visemes) continue;
    keys.clear();
    std::string cache_key;
    if (cache && !out_visemes) {
      cache_key = sp.id + '@' + std::to_string(sp.start_s) + '/' + std::to_string(sp.end_s) + '/' + std::to_string(sp.cut_s);
      if (auto it = cache->keys.find(cache_key); it != cache->keys.end()) {
        face.visemes.insert(face.visemes.end(), it->second.begin(), it->second.end());
        continue;
      }
    }
    const size_t first = face.visemes.size();
    if (!sp.given_visemes.empty()) {
      // A recording's visemes, on the plan's clock.
      for (face::VisemeKey k : sp.given_visemes) {
        k.start_s = sp.planned(k.start_s);
        k.end_s = sp.planned(k.end_s);
        keys.push_back(k);
        if (out_visemes && k.viseme != face::Viseme::sil && k.start_s < sp.cut_s)
          out_visemes->push_back({k.start_s, std::string(face::visemeShortName(face::index(k.viseme)))});
      }
    } else if (sp.audio) {
      // The voice's own phones, on the plan's clock.
      phones.clear();
      for (const auto& ph : sp.audio->phones) phones.push_back({sp.planned(ph.start_s), sp.planned(ph.end_s), ph.name});
      face::visemesFromPhones(phones, keys);
      // The timeline lists each phone's viseme at the phone's start; the second half of a
      // diphthong (ay = aa then ih) shapes the mouth but is no phone of its own.
      if (out_visemes) {
        size_t ph = 0;
        for (const auto& k : keys) {
          while (ph < phones.size() && phones[ph].start_s < k.start_s - 1e-9) ++ph;
          const bool at_phone = ph < phones.size() && std::abs(phones[ph].start_s - k.start_s) <= 1e-9;
          if (at_phone && k.viseme != face::Viseme::sil && k.start_s < sp.cut_s)
            out_visemes->push_back({k.start_s, std::string(face::visemeShortName(face::index(k.viseme)))});
        }
      }
    } else {
      face::visemesFromText(sp.text, sp.word_starts_s, sp.end_s, keys);
      if (out_visemes)
        for (const auto& k : keys)
          if (k.viseme != face::Viseme::sil && k.start_s < sp.cut_s)
            out_visemes->push_back({k.start_s, std::string(face::visemeShortName(face::index(k.viseme)))});
    }
    for (const auto& k : keys) {
      if (k.start_s >= sp.cut_s) break;
      face::VisemeKey cut = k;
      cut.end_s = std::min(cut.end_s, sp.cut_s);
      face.visemes.push_back(cut);
    }
    if (!cache_key.empty()) cache->keys.emplace(std::move(cache_key), std::vector<face::VisemeKey>(face.visemes.begin() + static_cast<std::ptrdiff_t>(first), face.visemes.end()));
  }
  for (const auto& [who, key] : run.lips) {
    if (who != index) continue;
    face.visemes.push_back(key);
    if (out_visemes && key.viseme != face::Viseme::sil)
      out_visemes->push_back({key.start_s, std::string(face::visemeShortName(face::index(key.viseme)))});
  }
  auto by_start = [](const face::VisemeKey& a, const face::VisemeKey& b) { return a.start_s < b.start_s; };
  if (!std::is_sorted(face.visemes.begin(), face.visemes.end(), by_start))
    std::stable_sort(face.visemes.begin(), face.visemes.end(), by_start);
  if (out_visemes)
    std::stable_sort(out_visemes->begin(), out_visemes->end(), [](const VisemeEvent& a, const VisemeEvent& b) { return a.time_s < b.time_s; });
  if (idle) {
    std::vector<double> gaze_shifts;
    for (const Program& p : run.programs)
      if (p.character == index && (p.kind == ProgramKind::Gaze || p.kind == ProgramKind::GazeShift)) gaze_shifts.push_back(p.t.start_s);
    std::sort(gaze_shifts.begin(), gaze_shifts.end());
    // Each character blinks on its own.
    face::planBlinks(duration_s, seed + static_cast<uint64_t>(index) * 0x9E3779B97F4A7C15ull, gaze_shifts, face.blinks);
  }
  return face;
}

CharacterPlan planCharacter(const CompiledRun& run, int index, double duration_s, bool idle, uint64_t seed) {
  return {programsFor(run, index, glm::vec3(0.0f)), facePlanFor(run, index, duration_s, seed, idle, nullptr)};
}

Realized realize(const std::vector<scheduler::BlockPlan>& plans, const character::Character& character,
                 const RealizeOptions& options, markup::Diagnostics& diagnostics) {
  Realized out;
  const GestureLexicon& lexicon = options.lexicon ? *options.lexicon : GestureLexicon::builtIn();
  CompileOptions copt;
  copt.scene = options.scene;
  copt.lexicon = &lexicon;
  copt.tts = options.tts;
  copt.recorded = options.recorded;
  CompiledRun run = compileRun(plans, copt, diagnostics);
  for (const SpeechProgram& sp : run.speeches)
    if (sp.audio) out.audio.push_back({sp.audio, sp.start_s, sp.cut_s, sp.character});
  out.realized = run.realized;
  out.characters = run.characters;

  double end_s = run.end_s;
  for (const auto& p : plans)
    if (scheduler::started(p)) end_s = std::max(end_s, p.end_s);
  // Settle: the last retraction and the filter come to rest.
  end_s += 0.5;
  if (end_s > options.max_duration_s) {
    diagnostics.report(markup::Severity::Warning, markup::BmlWarning::None, "DURATION_CAPPED", "", {},
                       "the run lasts " + std::to_string(static_cast<long long>(std::ceil(end_s))) + " s; realized up to " +
                           std::to_string(static_cast<long long>(options.max_duration_s)) + " s");
    end_s = options.max_duration_s;
  }
  const double fps = options.fps > 0 ? options.fps : 30.0;
  const auto frames = static_cast<size_t>(std::floor(end_s * fps)) + 1;
  out.duration_s = static_cast<double>(frames - 1) / fps;

  BodyOptions bopt;
  bopt.fps = fps;
  bopt.idle = options.idle;
  bopt.seed = options.seed;
  const size_t n = run.characters.size();
  // Side by side along the characters' common left-right axis, facing the front.
  const character::Rig rig = character::buildRig(character);
  const float spacing = 0.9f * rig.height_m / 1.7f;
  std::vector<glm::vec3> at(n);
  for (size_t k = 0; k < n; ++k) at[k] = glm::vec3((static_cast<float>(n - 1) * 0.5f - static_cast<float>(k)) * spacing, 0.0f, 0.0f);
  std::vector<CharacterFrame> cfs;
  cfs.reserve(n);
  for (size_t k = 0; k < n; ++k) {
    bopt.seed = options.seed + k;
    cfs.emplace_back(character, lexicon, bopt);
    CharacterTrack track;
    track.id = run.characters[k];
    FacePlan face = facePlanFor(run, static_cast<int>(k), out.duration_s, options.seed, options.idle, &track.visemes);
    cfs.back().setPlan(programsFor(run, static_cast<int>(k), at[k]), std::move(face));
    out.tracks.push_back(std::move(track));
  }
  std::vector<int> joint_offset(n, 0), mesh_offset(n, 0);
  if (n > 1) {
    std::vector<character::Placement> placements(n);
    for (size_t k = 0; k < n; ++k) placements[k] = {run.characters[k], rig.frame * at[k], 0.0f};
    out.combined = character::combineCopies(character, placements);
    joint_offset = out.combined->joint_offset;
    mesh_offset = out.combined->mesh_offset;
  }

  character::Animation& anim = out.animation;
  anim.fps = fps;
  anim.frames = frames;
  for (size_t k = 0; k < n; ++k) {
    CharacterTrack& track = out.tracks[k];
    track.humanoid_joints.assign(character::kHumanBoneCount, -1);
    for (int b = 0; b < character::kHumanBoneCount; ++b) {
      const int j = rig.bone[static_cast<size_t>(b)];
      if (j < 0) continue;
      track.humanoid_joints[static_cast<size_t>(b)] = static_cast<int>(anim.joints.size());
      anim.joints.push_back(j + joint_offset[k]);
    }
    if (const int hips = rig.joint(character::HumanBone::hips); hips >= 0) {
      if (k == 0) {
        anim.translation_joint = hips + joint_offset[k];
        anim.translations.reserve(frames);
      } else {
        track.hips_translation = static_cast<int>(anim.more_translations.size());
        anim.more_translations.push_back({hips + joint_offset[k], {}});
        anim.more_translations.back().values.reserve(frames);
      }
    }
    for (const auto& [mesh, first] : cfs[k].meshOffsets()) {
      track.morph_tracks.push_back(static_cast<int>(anim.morphs.size()));
      character::MeshWeightTrack m;
      m.mesh = mesh + mesh_offset[k];
      m.weights.reserve(frames * character.meshes[static_cast<size_t>(mesh)].target_names.size());
      anim.morphs.push_back(std::move(m));
    }
  }
  out.humanoid_joints = out.tracks[0].humanoid_joints;
  out.visemes = out.tracks[0].visemes;
  anim.rotations.reserve(frames * anim.joints.size());

  std::vector<body::Transform> local(rig.skeleton.rest_local.size());
  std::vector<glm::vec3> heads(n, glm::vec3(0.0f, 1.6f, 0.0f)), seen(n);
  for (size_t f = 0; f < frames; ++f) {
    const double t = static_cast<double>(f) / fps;
    for (size_t k = 0; k < n; ++k) {
      // The others' heads, in this character's frame (from the previous frame).
      if (n > 1) {
        for (size_t j = 0; j < n; ++j) seen[j] = heads[j] + at[j] - at[k];
        cfs[k].setCharacterHeads(seen);
      }
      cfs[k].frame(t);
      heads[k] = cfs[k].body().headPosition();
      character::toLocal(rig, cfs[k].pose(), local);
      for (int b = 0; b < character::kHumanBoneCount; ++b) {
        const int j = rig.bone[static_cast<size_t>(b)];
        if (j >= 0) anim.rotations.push_back(local[static_cast<size_t>(j)].rotation);
      }
      if (const int hips = rig.joint(character::HumanBone::hips); hips >= 0) {
        const glm::vec3 v = local[static_cast<size_t>(hips)].translation;
        if (k == 0) anim.translations.push_back(v);
        else anim.more_translations[static_cast<size_t>(out.tracks[k].hips_translation)].values.push_back(v);
      }
      const std::span<const float> weights = cfs[k].morphWeights();
      for (size_t m = 0; m < cfs[k].meshOffsets().size(); ++m) {
        const auto [mesh, first] = cfs[k].meshOffsets()[m];
        const size_t count = character.meshes[static_cast<size_t>(mesh)].target_names.size();
        auto& w = anim.morphs[static_cast<size_t>(out.tracks[k].morph_tracks[m])].weights;
        w.insert(w.end(), weights.begin() + first, weights.begin() + first + static_cast<long>(count));
      }
    }
    if (options.progress && (f % 64 == 0 || f + 1 == frames))
      options.progress(static_cast<double>(f + 1) / static_cast<double>(frames), options.progress_user);
  }
  // Behaviours that need bones the character lacks move nothing there: said once per run.
  {
    using HB = character::HumanBone;
    std::vector<HB> lacking;
    auto need = [&](HB b) {
      if (!rig.has(b) && std::find(lacking.begin(), lacking.end(), b) == lacking.end()) lacking.push_back(b);
    };
    for (const Program& p : run.programs) {
      switch (p.kind) {
        case ProgramKind::Gesture:
        case ProgramKind::Pointing:
          if (p.side >= 0) need(HB::rightUpperArm), need(HB::rightLowerArm);
          if (p.side <= 0) need(HB::leftUpperArm), need(HB::leftLowerArm);
          break;
        case ProgramKind::Head:
        case ProgramKind::HeadDirectionShift: need(HB::head); break;
        case ProgramKind::Gaze:
        case ProgramKind::GazeShift: need(HB::head); break;
        case ProgramKind::Posture:
        case ProgramKind::PostureShift:
        case ProgramKind::Locomotion:
          need(HB::hips), need(HB::leftUpperLeg), need(HB::rightUpperLeg);
          break;
        default: break;
      }
    }
    if (!lacking.empty()) {
      std::string names;
      for (HB b : lacking) names += (names.empty() ? "" : ", ") + std::string(character::humanBoneName(b));
      diagnostics.report(markup::Severity::Warning, markup::BmlWarning::None, "CHARACTER_LACKS_BONE", "", {},
                         "the character lacks the humanoid bones " + names + "; what would move them is skipped");
    }
  }
  std::vector<uint16_t> missing;
  for (const auto& cf : cfs)
    for (uint16_t c : cf.missingChannels())
      if (std::find(missing.begin(), missing.end(), c) == missing.end()) missing.push_back(c);
  if (!missing.empty()) {
    std::sort(missing.begin(), missing.end());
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
