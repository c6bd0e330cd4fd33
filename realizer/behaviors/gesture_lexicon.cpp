#include "realizer/behaviors/gesture_lexicon.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include <nlohmann/json.hpp>

#include "body/transform.h"
#include "character/rig.h"

namespace anima::realizer {

// realizer/data/gestures.json, embedded by CMake (gestures_data.cpp in the build tree).
extern const char* const kBuiltInGesturesJson;

namespace {

using json = nlohmann::json;

constexpr float kDeg = 3.14159265358979f / 180.0f;

glm::quat axisAngle(const glm::vec3& axis, float deg) { return glm::angleAxis(deg * kDeg, glm::normalize(axis)); }

std::string upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

struct Reader {
  std::string error;

  bool fail(const std::string& where, const std::string& what) {
    if (error.empty()) error = where + ": " + what;
    return false;
  }

  bool number(const json& v, const std::string& where, float& out) {
    if (!v.is_number()) return fail(where, "expected a number");
    double d = v.get<double>();
    if (!std::isfinite(d) || std::abs(d) > 1e4) return fail(where, "number out of range");
    out = static_cast<float>(d);
    return true;
  }

  bool numbers(const json& v, const std::string& where, float* out, size_t n) {
    if (!v.is_array() || v.size() != n) return fail(where, "expected " + std::to_string(n) + " numbers");
    for (size_t i = 0; i < n; ++i)
      if (!number(v[i], where + "[" + std::to_string(i) + "]", out[i])) return false;
    return true;
  }

  // Pose parameters (right arm) -> normalized rotations; see gestures.json's "about".
  bool pose(const json& v, const std::string& where, const std::map<std::string, std::array<float, 5>>& shapes,
            ArmPose& out) {
    if (!v.is_object()) return fail(where, "expected a pose object");
    float dir[3] = {-0.1f, -1.0f, 0.0f}, twist = 0, elbow = 0, supination = 0, wrist[2] = {0, 0}, shoulder[2] = {0, 0};
    for (const auto& [key, value] : v.items()) {
      const std::string at = where + "." + key;
      bool ok = true;
      if (key == "upper") ok = numbers(value, at, dir, 3);
      else if (key == "twist") ok = number(value, at, twist);
      else if (key == "elbow") ok = number(value, at, elbow);
      else if (key == "supination") ok = number(value, at, supination);
      else if (key == "wrist") ok = numbers(value, at, wrist, 2);
      else if (key == "shoulder") ok = numbers(value, at, shoulder, 2);
      else if (key == "shape") {
        if (!value.is_string()) return fail(at, "expected a hand shape name");
        auto it = shapes.find(upper(value.get<std::string>()));
        if (it == shapes.end()) return fail(at, "unknown hand shape \"" + value.get<std::string>() + "\"");
        out.curl_deg = it->second;
      } else return fail(at, "unknown key");
      if (!ok) return false;
    }
    glm::vec3 d(dir[0], dir[1], dir[2]);
    if (glm::length(d) < 1e-4f) return fail(where + ".upper", "zero direction");
    d = glm::normalize(d);
    if (d.x > 0.9f) return fail(where + ".upper", "points across the body (x must stay below 0.9)");
    elbow = std::clamp(elbow, 0.0f, 150.0f);
    out.shoulder = axisAngle({0, 0, 1}, -shoulder[0]) * axisAngle({0, 1, 0}, shoulder[1]);
    out.upper = axisAngle(d, -twist) * body::rotationBetween(glm::vec3(-1, 0, 0), d);
    out.lower = axisAngle({0, 1, 0}, elbow);
    out.hand = axisAngle({1, 0, 0}, -supination) * axisAngle({0, 0, 1}, wrist[0]) * axisAngle({0, 1, 0}, wrist[1]);
    return true;
  }

  bool handForm(const json& g, const std::string& where, const std::map<std::string, std::array<float, 5>>& shapes,
                HandForm& out) {
    if (!g.contains("ready")) return fail(where, "missing \"ready\"");
    if (!pose(g["ready"], where + ".ready", shapes, out.ready)) return false;
    if (!g.contains("stroke") || !g["stroke"].is_array() || g["stroke"].empty() || g["stroke"].size() > 16)
      return fail(where + ".stroke", "expected 1 to 16 poses");
    out.stroke.resize(g["stroke"].size());
    for (size_t i = 0; i < out.stroke.size(); ++i)
      if (!pose(g["stroke"][i], where + ".stroke[" + std::to_string(i) + "]", shapes, out.stroke[i])) return false;
    out.peak = 0;
    if (g.contains("peak")) {
      float p = 0;
      if (!number(g["peak"], where + ".peak", p)) return false;
      if (p < 0 || p >= static_cast<float>(out.stroke.size()) || p != std::floor(p))
        return fail(where + ".peak", "expected an index into stroke");
      out.peak = static_cast<int>(p);
    }
    return true;
  }
};

}  // namespace

ArmPose mirroredPose(const ArmPose& p) {
  ArmPose m = p;
  m.shoulder = character::mirrored(p.shoulder);
  m.upper = character::mirrored(p.upper);
  m.lower = character::mirrored(p.lower);
  m.hand = character::mirrored(p.hand);
  return m;
}

ArmPose blendPose(const ArmPose& a, const ArmPose& b, float u) {
  auto s = [u](const glm::quat& x, const glm::quat& y) { return glm::normalize(glm::slerp(x, body::alignHemisphere(y, x), u)); };
  ArmPose out;
  out.shoulder = s(a.shoulder, b.shoulder);
  out.upper = s(a.upper, b.upper);
  out.lower = s(a.lower, b.lower);
  out.hand = s(a.hand, b.hand);
  for (size_t i = 0; i < 5; ++i) out.curl_deg[i] = a.curl_deg[i] + (b.curl_deg[i] - a.curl_deg[i]) * u;
  return out;
}

const GestureLexicon& GestureLexicon::builtIn() {
  static const GestureLexicon lexicon = [] {
    GestureLexicon l;
    if (auto error = l.merge(kBuiltInGesturesJson)) {
      // The built-in file is tested; reaching this is a build defect, not bad input.
      l.forms_.clear();
    }
    return l;
  }();
  return lexicon;
}

std::optional<std::string> GestureLexicon::merge(std::string_view text) {
  json doc = json::parse(text.begin(), text.end(), nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) return std::string("not a JSON object");
  Reader r;
  std::map<std::string, std::array<float, 5>> shapes = shapes_;
  if (doc.contains("shapes")) {
    if (!doc["shapes"].is_object()) return std::string("shapes: expected an object");
    for (const auto& [name, s] : doc["shapes"].items()) {
      std::array<float, 5> curl{};
      if (!s.is_object() || !s.contains("curl")) return "shapes." + name + ": expected {\"curl\": [5 numbers]}";
      if (!r.numbers(s["curl"], "shapes." + name + ".curl", curl.data(), 5)) return r.error;
      shapes[upper(name)] = curl;
    }
  }
  ArmPose rest = rest_;
  if (doc.contains("rest") && !r.pose(doc["rest"], "rest", shapes, rest)) return r.error;
  std::map<std::string, GestureForm, std::less<>> forms = forms_;
  std::vector<std::pair<std::string, std::string>> same_as;
  if (doc.contains("gestures")) {
    if (!doc["gestures"].is_object()) return std::string("gestures: expected an object");
    for (const auto& [name, g] : doc["gestures"].items()) {
      const std::string where = "gestures." + name;
      if (!g.is_object()) return where + ": expected an object";
      GestureForm form;
      form.lexeme = upper(name);
      if (g.contains("description") && g["description"].is_string()) form.description = g["description"].get<std::string>();
      if (g.contains("timing")) {
        if (!g["timing"].is_string()) return where + ".timing: expected a lexeme of the built-in lexicon";
        form.timing = upper(g["timing"].get<std::string>());
      }
      if (g.contains("hands")) {
        std::string h = g["hands"].is_string() ? upper(g["hands"].get<std::string>()) : "";
        if (h == "BOTH") form.hands = Hands::Both;
        else if (h == "RIGHT" || h == "ONE" || h == "LEFT") form.hands = Hands::One;
        else return where + ".hands: expected RIGHT or BOTH";
      }
      if (g.contains("same_as")) {
        if (!g["same_as"].is_string()) return where + ".same_as: expected a lexeme";
        same_as.emplace_back(form.lexeme, upper(g["same_as"].get<std::string>()));
        forms[form.lexeme] = form;
        continue;
      }
      if (!r.handForm(g, where, shapes, form.right)) return r.error;
      if (g.contains("left")) {
        HandForm left;
        if (!r.handForm(g["left"], where + ".left", shapes, left)) return r.error;
        form.left = std::move(left);
      }
      forms[form.lexeme] = std::move(form);
    }
  }
  for (const auto& [name, target] : same_as) {
    auto it = forms.find(target);
    if (it == forms.end() || !it->second.right.stroke.size()) return "gestures." + name + ".same_as: unknown lexeme " + target;
    GestureForm copy = it->second;
    copy.lexeme = name;
    copy.timing = forms[name].timing;
    if (!forms[name].description.empty()) copy.description = forms[name].description;
    forms[name] = std::move(copy);
  }
  std::map<std::string, PostureArms, std::less<>> postures = postures_;
  if (doc.contains("postures")) {
    if (!doc["postures"].is_object()) return std::string("postures: expected an object");
    for (const auto& [name, v] : doc["postures"].items()) {
      const std::string where = "postures." + name;
      if (!v.is_object() || !v.contains("right")) return where + ": expected {\"right\": POSE}";
      PostureArms arms;
      if (!r.pose(v["right"], where + ".right", shapes, arms.right)) return r.error;
      if (v.contains("left")) {
        ArmPose left;
        if (!r.pose(v["left"], where + ".left", shapes, left)) return r.error;
        arms.left = left;
      }
      postures[upper(name)] = arms;
    }
  }
  std::map<std::string, std::string, std::less<>> aliases = aliases_;
  if (doc.contains("aliases")) {
    if (!doc["aliases"].is_object()) return std::string("aliases: expected an object");
    for (const auto& [name, target] : doc["aliases"].items()) {
      if (!target.is_string()) return "aliases." + name + ": expected a lexeme";
      std::string t = upper(target.get<std::string>());
      if (forms.find(t) == forms.end()) return "aliases." + name + ": unknown lexeme " + t;
      aliases[upper(name)] = t;
    }
  }
  rest_ = rest;
  postures_ = std::move(postures);
  shapes_ = std::move(shapes);
  forms_ = std::move(forms);
  aliases_ = std::move(aliases);
  return std::nullopt;
}

const GestureForm* GestureLexicon::find(std::string_view lexeme) const {
  auto it = forms_.find(lexeme);
  return it == forms_.end() ? nullptr : &it->second;
}

GestureMatch GestureLexicon::resolve(std::string_view name) const {
  GestureMatch m;
  const std::string u = upper(name);
  if ((m.form = find(u))) {
    m.exact = true;
    return m;
  }
  auto viaAlias = [&](std::string_view token) -> const GestureForm* {
    if (const GestureForm* f = find(token)) return f;
    auto a = aliases_.find(token);
    return a == aliases_.end() ? nullptr : find(a->second);
  };
  // Split into tokens on '_', '-', ' ' and lower-to-upper case changes of the original name.
  std::vector<std::string> tokens;
  std::string cur;
  for (size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    const bool sep = c == '_' || c == '-' || c == ' ' || c == '.';
    const bool camel = i > 0 && std::isupper(static_cast<unsigned char>(c)) && std::islower(static_cast<unsigned char>(name[i - 1]));
    if ((sep || camel) && !cur.empty()) tokens.push_back(upper(cur)), cur.clear();
    if (!sep) cur += c;
  }
  if (!cur.empty()) tokens.push_back(upper(cur));
  std::string side;
  if (!tokens.empty()) {
    const std::string& last = tokens.back();
    if (last == "R" || last == "RIGHT" || last == "RH") m.hand = 1, side = "right hand";
    else if (last == "L" || last == "LEFT" || last == "LH") m.hand = -1, side = "left hand";
  }
  const GestureForm* hit = viaAlias(u);
  for (size_t i = 0; !hit && i < tokens.size(); ++i) hit = viaAlias(tokens[i]);
  if (!hit) return m;
  m.form = hit;
  m.how = std::string(name) + " read as " + hit->lexeme + (side.empty() ? "" : " (" + side + ")");
  return m;
}

}  // namespace anima::realizer
