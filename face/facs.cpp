// FACS AU -> ARKit blendshape table (Ekman, Friesen & Hager 2002; ARKit pairings after
// shared/reference/vocabularies.md §5, which marks them as suggestions). The weights say how far a
// fully contracted AU moves each shape; secondary shapes carry the appearance changes the manual
// lists for the AU (AU6 also narrows the eye aperture, AU27 also stretches the lips).
#include "face/facs.h"

#include <algorithm>
#include <array>

namespace anima::face {

namespace {

using A = Arkit;

constexpr AuShape kAuTable[] = {
    {1, A::browInnerUp, 1.0f},
    {2, A::browOuterUpLeft, 1.0f}, {2, A::browOuterUpRight, 1.0f},
    {4, A::browDownLeft, 1.0f}, {4, A::browDownRight, 1.0f},
    {5, A::eyeWideLeft, 1.0f}, {5, A::eyeWideRight, 1.0f},
    {6, A::cheekSquintLeft, 1.0f}, {6, A::cheekSquintRight, 1.0f},
    {6, A::eyeSquintLeft, 0.4f}, {6, A::eyeSquintRight, 0.4f},
    {7, A::eyeSquintLeft, 1.0f}, {7, A::eyeSquintRight, 1.0f},
    {9, A::noseSneerLeft, 1.0f}, {9, A::noseSneerRight, 1.0f},
    {9, A::mouthUpperUpLeft, 0.2f}, {9, A::mouthUpperUpRight, 0.2f},
    {10, A::mouthUpperUpLeft, 1.0f}, {10, A::mouthUpperUpRight, 1.0f},
    {11, A::mouthUpperUpLeft, 0.3f}, {11, A::mouthUpperUpRight, 0.3f},
    {11, A::noseSneerLeft, 0.2f}, {11, A::noseSneerRight, 0.2f},
    {12, A::mouthSmileLeft, 1.0f}, {12, A::mouthSmileRight, 1.0f},
    {13, A::mouthSmileLeft, 0.5f}, {13, A::mouthSmileRight, 0.5f},
    {13, A::cheekSquintLeft, 0.5f}, {13, A::cheekSquintRight, 0.5f},
    {14, A::mouthDimpleLeft, 1.0f}, {14, A::mouthDimpleRight, 1.0f},
    {15, A::mouthFrownLeft, 1.0f}, {15, A::mouthFrownRight, 1.0f},
    {16, A::mouthLowerDownLeft, 1.0f}, {16, A::mouthLowerDownRight, 1.0f},
    {17, A::mouthShrugLower, 1.0f}, {17, A::mouthShrugUpper, 0.3f},
    {18, A::mouthPucker, 1.0f},
    {19, A::tongueOut, 1.0f}, {19, A::jawOpen, 0.2f},
    {20, A::mouthStretchLeft, 1.0f}, {20, A::mouthStretchRight, 1.0f},
    {22, A::mouthFunnel, 1.0f},
    {23, A::mouthPressLeft, 0.5f}, {23, A::mouthPressRight, 0.5f},
    {23, A::mouthRollLower, 0.3f}, {23, A::mouthRollUpper, 0.3f},
    {24, A::mouthPressLeft, 1.0f}, {24, A::mouthPressRight, 1.0f},
    {25, A::jawOpen, 0.12f}, {25, A::mouthLowerDownLeft, 0.35f}, {25, A::mouthLowerDownRight, 0.35f},
    {26, A::jawOpen, 0.5f},
    {27, A::jawOpen, 1.0f}, {27, A::mouthStretchLeft, 0.4f}, {27, A::mouthStretchRight, 0.4f},
    {28, A::mouthRollLower, 1.0f}, {28, A::mouthRollUpper, 1.0f},
    {29, A::jawForward, 1.0f},
    {34, A::cheekPuff, 1.0f},
    {41, A::eyeBlinkLeft, 0.3f}, {41, A::eyeBlinkRight, 0.3f},
    {42, A::eyeBlinkLeft, 0.7f}, {42, A::eyeBlinkRight, 0.7f},
    {43, A::eyeBlinkLeft, 1.0f}, {43, A::eyeBlinkRight, 1.0f},
    {44, A::eyeSquintLeft, 0.7f}, {44, A::eyeSquintRight, 0.7f},
    {44, A::eyeBlinkLeft, 0.2f}, {44, A::eyeBlinkRight, 0.2f},
    {45, A::eyeBlinkLeft, 1.0f}, {45, A::eyeBlinkRight, 1.0f},
    {46, A::eyeBlinkLeft, 1.0f}, {46, A::eyeBlinkRight, 1.0f},
    // 61/62 eyes turn left/right (the face's own left): one eye looks out, the other in.
    {61, A::eyeLookOutLeft, 1.0f}, {61, A::eyeLookInRight, 1.0f},
    {62, A::eyeLookInLeft, 1.0f}, {62, A::eyeLookOutRight, 1.0f},
    {63, A::eyeLookUpLeft, 1.0f}, {63, A::eyeLookUpRight, 1.0f},
    {64, A::eyeLookDownLeft, 1.0f}, {64, A::eyeLookDownRight, 1.0f},
};

constexpr int kMaxAu = 64;

struct Range {
  std::uint8_t first = 0;
  std::uint8_t count = 0;
};

// Rows of each AU, computed once at compile time; also proves the table is sorted.
constexpr std::array<Range, kMaxAu + 1> kRanges = [] {
  std::array<Range, kMaxAu + 1> r{};
  for (std::size_t i = 0; i < std::size(kAuTable); ++i) {
    const AuShape& s = kAuTable[i];
    if (r[s.au].count == 0) r[s.au].first = static_cast<std::uint8_t>(i);
    ++r[s.au].count;
  }
  return r;
}();

constexpr bool sortedByAu() {
  for (std::size_t i = 1; i < std::size(kAuTable); ++i)
    if (kAuTable[i - 1].au > kAuTable[i].au) return false;
  return true;
}
static_assert(sortedByAu(), "kAuTable must be sorted by AU");
static_assert(std::size(kAuTable) < 256, "kRanges stores uint8_t offsets");

}  // namespace

std::span<const AuShape> auTable() { return kAuTable; }

std::span<const AuShape> auShapes(int au) {
  if (au < 0 || au > kMaxAu) return {};
  const Range r = kRanges[static_cast<std::size_t>(au)];
  return std::span<const AuShape>(kAuTable).subspan(r.first, r.count);
}

bool isClaimedAu(int au) { return !auShapes(au).empty(); }

bool addAu(const AuActivation& a, float weight01, FaceWeights& out) {
  const std::span<const AuShape> rows = auShapes(a.au);
  if (rows.empty()) return false;
  Side side = a.side;
  if (a.au == 46 && side == Side::Both) side = Side::Left;
  const float w = a.intensity01 * weight01;
  for (const AuShape& row : rows) {
    const ChannelSide cs = channelSide(row.shape);
    float k = 1.0f;
    if (side == Side::Left) k = cs == ChannelSide::Right ? 0.0f : cs == ChannelSide::Center ? 0.5f : 1.0f;
    else if (side == Side::Right) k = cs == ChannelSide::Left ? 0.0f : cs == ChannelSide::Center ? 0.5f : 1.0f;
    // AU 61/62 move both eyes as a pair: a side restriction there would cross the eyes.
    if (a.au == 61 || a.au == 62) k = 1.0f;
    out.arkit[index(row.shape)] += w * row.weight01 * k;
  }
  return true;
}

std::optional<float> intensityFromLetter(char letter) {
  switch (letter) {
    case 'A': case 'a': return 0.15f;
    case 'B': case 'b': return 0.35f;
    case 'C': case 'c': return 0.6f;
    case 'D': case 'd': return 0.8f;
    case 'E': case 'e': return 1.0f;
    default: return std::nullopt;
  }
}

}  // namespace anima::face
