// Face channel binding: names from vocabularies.md §2-§4; fallbacks (visemes to VRM lip-sync
// presets, blinks to VRM blink expressions, jaw and eye bones) follow its "suggested" columns.

#include "character/face_binding.h"

#include <algorithm>
#include <cctype>

namespace anima::character {
namespace {

bool equalsNoCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  }
  return true;
}

template <class Pred>
std::vector<MorphBind> collect(const Character& c, Pred match) {
  std::vector<MorphBind> out;
  for (size_t m = 0; m < c.meshes.size(); ++m) {
    const auto& names = c.meshes[m].target_names;
    for (size_t t = 0; t < names.size(); ++t) {
      if (match(std::string_view(names[t]))) {
        out.push_back({static_cast<int>(m), static_cast<int>(t), 1.0f});
        break;
      }
    }
  }
  return out;
}

std::string faceCapName(std::string_view name) {
  if (name.size() > 4 && name.substr(name.size() - 4) == "Left") return std::string(name.substr(0, name.size() - 4)) + "_L";
  if (name.size() > 5 && name.substr(name.size() - 5) == "Right") return std::string(name.substr(0, name.size() - 5)) + "_R";
  return {};
}

const Expression* findExpression(const Character& c, std::string_view name) {
  for (const Expression& e : c.expressions) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

ChannelBinding viaExpression(const Character& c, std::string_view channel, std::string_view expression, float scale) {
  ChannelBinding b{std::string(channel), BindVia::None, {}, -1};
  if (const Expression* e = findExpression(c, expression)) {
    b.via = BindVia::Expression;
    for (MorphBind m : e->binds) {
      m.weight01 *= scale;
      b.morphs.push_back(m);
    }
  }
  return b;
}

// Suggested viseme fallbacks to VRM lip-sync presets (vocabularies.md §4.1), with their scale.
struct VisemeFallback {
  std::string_view expression;
  float scale;
};
constexpr VisemeFallback kVisemeFallback[15] = {
    {"", 0.0f},   {"", 0.0f},   {"ih", 0.4f}, {"ee", 0.4f}, {"ee", 0.4f}, {"aa", 0.4f}, {"ou", 0.4f}, {"ih", 0.4f},
    {"ee", 0.4f}, {"ou", 0.4f}, {"aa", 1.0f}, {"ee", 1.0f}, {"ih", 1.0f}, {"oh", 1.0f}, {"ou", 1.0f}};

}  // namespace

std::vector<MorphBind> findMorphs(const Character& c, std::string_view name) {
  auto out = collect(c, [&](std::string_view n) { return n == name; });
  if (!out.empty()) return out;
  out = collect(c, [&](std::string_view n) { return equalsNoCase(n, name); });
  if (!out.empty()) return out;
  out = collect(c, [&](std::string_view n) {
    const auto dot = n.find_last_of('.');
    return dot != std::string_view::npos && equalsNoCase(n.substr(dot + 1), name);
  });
  if (!out.empty()) return out;
  const std::string fc = faceCapName(name);
  if (!fc.empty()) out = collect(c, [&](std::string_view n) { return equalsNoCase(n, fc); });
  return out;
}

FaceBinding bindFace(const Character& c) {
  FaceBinding fb;
  fb.jaw = c.bone(HumanBone::jaw);
  fb.left_eye = c.bone(HumanBone::leftEye);
  fb.right_eye = c.bone(HumanBone::rightEye);
  for (std::string_view name : kArkitShapes) {
    ChannelBinding b{std::string(name), BindVia::None, findMorphs(c, name), -1};
    if (!b.morphs.empty()) {
      b.via = BindVia::Morph;
    } else if (name == "eyeBlinkLeft" || name == "eyeBlinkRight") {
      b = viaExpression(c, name, name == "eyeBlinkLeft" ? "blinkLeft" : "blinkRight", 1.0f);
      if (b.via == BindVia::None) b = viaExpression(c, name, "blink", 1.0f);
    } else if ((name == "jawOpen" || name == "jawLeft" || name == "jawRight" || name == "jawForward") && fb.jaw >= 0) {
      b.via = BindVia::Bone;
      b.joint = fb.jaw;
    } else if (name.rfind("eyeLook", 0) == 0) {
      const bool left = name.size() > 4 && name.substr(name.size() - 4) == "Left";
      const int eye = left ? fb.left_eye : fb.right_eye;
      if (eye >= 0) {
        b.via = BindVia::Bone;
        b.joint = eye;
      }
    }
    fb.arkit.push_back(std::move(b));
  }
  for (size_t v = 0; v < kVisemeMorphs.size(); ++v) {
    const std::string_view name = kVisemeMorphs[v];
    ChannelBinding b{std::string(name), BindVia::None, findMorphs(c, name), -1};
    if (!b.morphs.empty()) {
      b.via = BindVia::Morph;
    } else if (!kVisemeFallback[v].expression.empty()) {
      b = viaExpression(c, name, kVisemeFallback[v].expression, kVisemeFallback[v].scale);
    }
    fb.visemes.push_back(std::move(b));
  }
  for (std::string_view name : kVrmExpressions) {
    ChannelBinding b = viaExpression(c, name, name, 1.0f);
    if (b.via == BindVia::None) {
      b.morphs = findMorphs(c, name);
      if (!b.morphs.empty()) b.via = BindVia::Morph;
    }
    fb.expressions.push_back(std::move(b));
  }
  return fb;
}

}  // namespace anima::character
