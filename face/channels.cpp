// Channel names (ARKit 52, Oculus 15 under Ready Player Me morph names) and the side of each
// ARKit channel, derived from its name so that the two lists cannot drift apart.
#include "face/channels.h"

namespace anima::face {

namespace {

constexpr std::array<std::string_view, kVisemeCount> kVisemeShortNames = {
    "sil", "PP", "FF", "TH", "DD", "kk", "CH", "SS", "nn", "RR", "aa", "E", "ih", "oh", "ou"};

// mouthLeft/mouthRight and jawLeft/jawRight move the whole mouth or jaw towards a side: they are
// directions, not one side's muscles, so they count as Center (a left AU must not move the jaw).
constexpr ChannelSide sideOf(std::string_view name) {
  if (name == "mouthLeft" || name == "mouthRight" || name == "jawLeft" || name == "jawRight")
    return ChannelSide::Center;
  if (name.ends_with("Left")) return ChannelSide::Left;
  if (name.ends_with("Right")) return ChannelSide::Right;
  return ChannelSide::Center;
}

constexpr std::array<ChannelSide, kArkitCount> kSides = [] {
  std::array<ChannelSide, kArkitCount> s{};
  for (std::size_t i = 0; i < kArkitCount; ++i) s[i] = sideOf(kArkitNames[i]);
  return s;
}();

}  // namespace

std::string_view arkitName(std::size_t i) { return i < kArkitCount ? kArkitNames[i] : std::string_view(); }
std::string_view visemeName(std::size_t i) { return i < kVisemeCount ? kVisemeMorphNames[i] : std::string_view(); }
std::string_view visemeShortName(std::size_t i) {
  return i < kVisemeCount ? kVisemeShortNames[i] : std::string_view();
}
ChannelSide channelSide(Arkit a) { return kSides[index(a)]; }

}  // namespace anima::face
