#include "realizer/frame/character_frame.h"

#include <algorithm>

#include "character/face_binding.h"

namespace anima::realizer {

CharacterFrame::CharacterFrame(const character::Character& character, const GestureLexicon& lexicon, BodyOptions options)
    : rig_(character::buildRig(character)), body_(rig_, lexicon, options) {
  uint32_t slot = 0;
  for (size_t m = 0; m < character.meshes.size(); ++m) {
    const auto& mesh = character.meshes[m];
    if (mesh.target_names.empty()) continue;
    mesh_offsets_.emplace_back(static_cast<int>(m), slot);
    for (size_t t = 0; t < mesh.target_names.size(); ++t)
      rest_morphs_.push_back(t < mesh.default_weights.size() ? mesh.default_weights[t] : 0.0f);
    slot += static_cast<uint32_t>(mesh.target_names.size());
  }
  morphs_ = rest_morphs_;
  const character::FaceBinding binding = character::bindFace(character);
  auto bind = [&](const character::ChannelBinding& c, uint16_t channel) {
    if (c.via == character::BindVia::Morph || c.via == character::BindVia::Expression) {
      for (const auto& mb : c.morphs) {
        auto it = std::find_if(mesh_offsets_.begin(), mesh_offsets_.end(), [&](const auto& o) { return o.first == mb.mesh; });
        if (it == mesh_offsets_.end() || mb.target < 0) continue;
        slots_.push_back({channel, it->second + static_cast<uint32_t>(mb.target), mb.weight01});
        bound_[channel] = true;
      }
    } else if (c.via == character::BindVia::Bone) {
      bound_[channel] = true;  // jaw and eyes: the body moves those bones
    }
  };
  for (size_t i = 0; i < binding.arkit.size() && i < face::kArkitCount; ++i) bind(binding.arkit[i], static_cast<uint16_t>(i));
  for (size_t i = 0; i < binding.visemes.size() && i < face::kVisemeCount; ++i)
    bind(binding.visemes[i], static_cast<uint16_t>(face::kArkitCount + i));
  jaw_bone_ = rig_.joint(character::HumanBone::jaw) >= 0 && binding.arkit.size() > face::index(face::Arkit::jawOpen) &&
                      binding.arkit[face::index(face::Arkit::jawOpen)].via == character::BindVia::Bone
                  ? 1 : -1;
  // Eye look shapes follow the eye bones' rotation in the body; binding them too would turn the
  // eyes twice.
  for (size_t i = 0; i < face::kArkitCount; ++i) {
    const std::string_view n = face::arkitName(i);
    if (n.rfind("eyeLook", 0) == 0) bound_[i] = eye_look_[i] = true;
  }
}

void CharacterFrame::setPlan(std::vector<Program> body, FacePlan face) {
  body_.setPrograms(std::move(body));
  setFacePlan(std::move(face));
  used_.fill(false);
}

void CharacterFrame::updatePlan(std::vector<Program> body, FacePlan face) {
  body_.updatePrograms(std::move(body));
  setFacePlan(std::move(face));
}

void CharacterFrame::setFacePlan(FacePlan face) {
  face_plan_ = std::move(face);
  std::stable_sort(face_plan_.programs.begin(), face_plan_.programs.end(), [](const face::FaceProgram& a, const face::FaceProgram& b) {
    return a.times.start_s != b.times.start_s ? a.times.start_s < b.times.start_s : a.order < b.order;
  });
  viseme_cursor_ = 0;
}

void CharacterFrame::frame(double t) {
  body_.frame(t);
  pose_ = body_.pose();
  face_ = face::FaceWeights{};
  face::FaceFrameJob job;
  job.programs = face_plan_.programs;
  job.visemes = face_plan_.visemes;
  job.viseme_cursor = &viseme_cursor_;
  job.blinks = face_plan_.blinks;
  job.t_s = t;
  job.eye_pitch_rad = body_.eyePitch();
  job.out = &face_;
  job.run();
  // The eye look shapes come from the eyes' rotation, which the body already did.
  for (size_t i = 0; i < face::kArkitCount; ++i)
    if (eye_look_[i]) face_.arkit[i] = 0.0f;
  for (size_t i = 0; i < face::kArkitCount; ++i) used_[i] = used_[i] || face_.arkit[i] > 0.05f;
  for (size_t i = 0; i < face::kVisemeCount; ++i) used_[face::kArkitCount + i] = used_[face::kArkitCount + i] || face_.viseme[i] > 0.05f;

  std::copy(rest_morphs_.begin(), rest_morphs_.end(), morphs_.begin());
  for (const MorphSlot& s : slots_) {
    const float w = s.channel < face::kArkitCount ? face_.arkit[s.channel] : face_.viseme[s.channel - face::kArkitCount];
    float& m = morphs_[s.slot];
    m = std::min(1.0f, m + w * s.weight01);
  }
  if (jaw_bone_ >= 0) {
    // No jawOpen morph: the jaw bone opens instead (about 20 degrees at 1).
    const float open = face_.arkit[face::index(face::Arkit::jawOpen)];
    auto& q = pose_.rotation[static_cast<size_t>(character::HumanBone::jaw)];
    q = glm::angleAxis(open * 0.35f, glm::vec3(1, 0, 0)) * q;
  }
}

std::vector<uint16_t> CharacterFrame::missingChannels() const {
  std::vector<uint16_t> out;
  for (size_t i = 0; i < used_.size(); ++i)
    if (used_[i] && !bound_[i]) out.push_back(static_cast<uint16_t>(i));
  return out;
}

}  // namespace anima::realizer
