#include "speech/voices.h"

#include <algorithm>
#include <array>

namespace anima::speech {
namespace {
// Distinct speakers first (kal and kal16 are the same speaker at two rates).
constexpr std::array<std::string_view, 5> kAssignmentOrder = {"kal16", "slt", "rms", "awb", "kal"};
}  // namespace

std::optional<std::string> parseVoiceOption(std::string_view value, VoiceOptions& options) {
  const size_t eq = value.find('=');
  const std::string_view name = eq == std::string_view::npos ? value : value.substr(eq + 1);
  const std::optional<FliteVoice> voice = FliteVoice::open(name);
  if (!voice) {
    std::string known;
    for (std::string_view n : fliteVoiceNames()) known += (known.empty() ? "" : ", ") + std::string(n);
    return "unknown voice \"" + std::string(name) + "\"; voices: " + known;
  }
  if (eq == std::string_view::npos) options.all = voice;
  else options.per_character.emplace_back(std::string(value.substr(0, eq)), *voice);
  return std::nullopt;
}

std::vector<VoiceAssignment> assignVoices(std::span<const std::string> characters, const VoiceOptions& options) {
  std::vector<VoiceAssignment> out;
  std::vector<std::string_view> taken;
  auto explicitVoice = [&](const std::string& id) -> std::optional<FliteVoice> {
    for (const auto& [cid, v] : options.per_character)
      if (cid == id) return v;
    return std::nullopt;
  };
  for (const auto& [cid, v] : options.per_character) taken.push_back(v.name());
  std::vector<std::string_view> order;
  if (options.all) order.push_back(options.all->name());
  for (std::string_view n : kAssignmentOrder)
    if (std::find(order.begin(), order.end(), n) == order.end()) order.push_back(n);
  size_t cycle = 0;
  for (const std::string& id : characters) {
    if (std::any_of(out.begin(), out.end(), [&](const VoiceAssignment& a) { return a.character == id; })) continue;
    if (std::optional<FliteVoice> v = explicitVoice(id)) {
      out.push_back({id, *v});
      continue;
    }
    std::string_view pick;
    for (std::string_view n : order)
      if (std::find(taken.begin(), taken.end(), n) == taken.end()) {
        pick = n;
        break;
      }
    if (pick.empty()) pick = order[cycle++ % order.size()];
    taken.push_back(pick);
    out.push_back({id, *FliteVoice::open(pick)});
  }
  return out;
}

std::vector<std::string> charactersInOrder(const markup::Document& document) {
  std::vector<std::string> out;
  auto add = [&](const std::string& id) {
    if (std::find(out.begin(), out.end(), id) == out.end()) out.push_back(id);
  };
  for (const markup::Block& block : document.blocks) {
    add(block.character);
    for (const markup::Behavior& b : block.behaviors)
      if (!b.character.empty()) add(b.character);
  }
  return out;
}

}  // namespace anima::speech
