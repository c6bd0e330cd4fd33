#include "realizer/outputs/timeline.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "character/humanoid.h"

namespace anima::realizer {
namespace {

void number(std::string& out, double v) {
  if (!std::isfinite(v)) v = 0.0;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  // Trim trailing zeros (keep one digit after the point) and "-0".
  std::string s(buf);
  while (s.size() > 3 && s.back() == '0' && s[s.size() - 2] != '.') s.pop_back();
  if (s == "-0.0") s = "0.0";
  out += s;
}

void string(std::string& out, std::string_view s) {
  out += '"';
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') out += '\\', out += c;
    else if (u < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", u);
      out += buf;
    } else out += c;
  }
  out += '"';
}

}  // namespace

namespace {

// "bones":{...},"morphs":{...},"visemes":[...] of one character.
void characterParts(std::string& out, const Realized& r, const CharacterTrack& track, const character::Character& one) {
  const auto& a = r.animation;
  const size_t nj = a.joints.size();
  const std::vector<glm::vec3>& hips = track.hips_translation < 0 ? a.translations
                                                                  : a.more_translations[static_cast<size_t>(track.hips_translation)].values;
  out += "\"bones\":{";
  bool first = true;
  for (int b = 0; b < character::kHumanBoneCount; ++b) {
    const int k = track.humanoid_joints.empty() ? -1 : track.humanoid_joints[static_cast<size_t>(b)];
    if (k < 0) continue;
    if (!first) out += ',';
    first = false;
    string(out, character::humanBoneName(character::humanBoneAt(b)));
    out += ":{\"rotation\":[";
    for (size_t f = 0; f < a.frames; ++f) {
      const glm::quat& q = a.rotations[f * nj + static_cast<size_t>(k)];
      if (f) out += ',';
      out += '[';
      number(out, q.x), out += ',', number(out, q.y), out += ',', number(out, q.z), out += ',', number(out, q.w);
      out += ']';
    }
    out += "]";
    if (b == static_cast<int>(character::HumanBone::hips) && hips.size() == a.frames) {
      out += ",\"translation\":[";
      for (size_t f = 0; f < a.frames; ++f) {
        const glm::vec3& v = hips[f];
        if (f) out += ',';
        out += '[';
        number(out, v.x), out += ',', number(out, v.y), out += ',', number(out, v.z);
        out += ']';
      }
      out += "]";
    }
    out += '}';
  }
  out += "},\"morphs\":{";
  // Per target name, the largest weight over the character's meshes that have it.
  std::map<std::string, std::vector<float>> morphs;
  const character::Character& file = r.fileCharacter(one);
  for (int t_index : track.morph_tracks) {
    const auto& m = a.morphs[static_cast<size_t>(t_index)];
    const auto& mesh = file.meshes[static_cast<size_t>(m.mesh)];
    const size_t nt = mesh.target_names.size();
    for (size_t t = 0; t < nt; ++t) {
      auto& w = morphs[mesh.target_names[t]];
      if (w.empty()) w.assign(a.frames, 0.0f);
      for (size_t f = 0; f < a.frames; ++f) w[f] = std::max(w[f], m.weights[f * nt + t]);
    }
  }
  first = true;
  for (const auto& [name, w] : morphs) {
    if (!first) out += ',';
    first = false;
    string(out, name);
    out += ":[";
    for (size_t f = 0; f < w.size(); ++f) {
      if (f) out += ',';
      number(out, w[f]);
    }
    out += ']';
  }
  out += "},\"visemes\":[";
  for (size_t i = 0; i < track.visemes.size(); ++i) {
    if (i) out += ',';
    out += "{\"time\":";
    number(out, track.visemes[i].time_s);
    out += ",\"viseme\":";
    string(out, track.visemes[i].viseme);
    out += '}';
  }
  out += "]";
}

}  // namespace

std::string timelineJson(const Realized& r, const character::Character& character, const std::vector<FeedbackEvent>& feedback) {
  const auto& a = r.animation;
  std::string out;
  out.reserve(a.rotations.size() * 40 + 4096);
  out += "{\"anima\":\"timeline/1\",\"fps\":";
  number(out, a.fps);
  out += ",\"duration\":";
  number(out, r.duration_s);
  out += ',';
  if (r.tracks.size() == 1) {
    characterParts(out, r, r.tracks[0], character);
  } else {
    out += "\"characters\":{";
    for (size_t k = 0; k < r.tracks.size(); ++k) {
      if (k) out += ',';
      string(out, r.tracks[k].id);
      out += ":{";
      characterParts(out, r, r.tracks[k], character);
      out += '}';
    }
    out += '}';
  }
  out += ",\"feedback\":[";
  for (size_t i = 0; i < feedback.size(); ++i) {
    if (i) out += ',';
    out += "{\"time\":";
    number(out, feedback[i].time_s);
    out += ",\"line\":";
    string(out, feedback[i].line);
    out += '}';
  }
  out += "]}\n";
  return out;
}

}  // namespace anima::realizer
