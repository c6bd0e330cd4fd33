// MPEG-4 FAP -> ARKit (ISO/IEC 14496-2 Annex C; FAP names and units as in vocabularies.md §7 and
// markup/detail/fml_faps.h). A FAP is a displacement of one feature point in face units; ARKit
// shapes are ratios of a sculpted extreme, so each FAP gets a full-scale displacement, and the
// positive and the negative direction each pick a shape. Directions follow the standard's table:
// jaw and lower lip positive down/open, upper lip positive down, corners and brows positive up,
// eyelids positive closing, eyeball pitch positive down, yaw positive to the face's left.
#include "face/fap.h"

#include <cmath>

namespace anima::face {

namespace {

using A = Arkit;
constexpr A kNone = static_cast<A>(255);

struct FapRow {
  std::uint8_t fap;
  float full_fapu;   // |value| at which the shape reaches 1
  A positive;        // shape for value > 0 (kNone: no shape)
  A negative;        // shape for value < 0
  float share = 1.0f;  // how much of the shape this FAP drives (two lip FAPs share one centre shape)
};

constexpr FapRow kFaps[] = {
    {3, 1024, A::jawOpen, kNone},                                       // open_jaw (MNS)
    {4, 512, kNone, A::mouthUpperUpLeft, 0.5f},                         // lower_t_midlip: up = raise
    {5, 512, A::mouthShrugLower, A::mouthLowerDownLeft, 0.5f},          // raise_b_midlip
    {6, 512, A::mouthStretchLeft, A::mouthPucker, 1.0f},                // stretch_l_cornerlip (MW)
    {7, 512, A::mouthStretchRight, A::mouthPucker, 1.0f},               // stretch_r_cornerlip
    {8, 512, kNone, A::mouthUpperUpLeft},                               // lower_t_lip_lm
    {9, 512, kNone, A::mouthUpperUpRight},                              // lower_t_lip_rm
    {10, 512, A::mouthShrugLower, A::mouthLowerDownLeft, 0.5f},         // raise_b_lip_lm
    {11, 512, A::mouthShrugLower, A::mouthLowerDownRight, 0.5f},        // raise_b_lip_rm
    {12, 512, A::mouthSmileLeft, A::mouthFrownLeft},                    // raise_l_cornerlip (MNS)
    {13, 512, A::mouthSmileRight, A::mouthFrownRight},                  // raise_r_cornerlip
    {14, 512, A::jawForward, kNone},                                    // thrust_jaw
    {15, 512, A::jawRight, A::jawLeft},                                 // shift_jaw (positive right)
    {16, 512, A::mouthPucker, A::mouthRollLower, 0.5f},                 // push_b_lip
    {17, 512, A::mouthPucker, A::mouthRollUpper, 0.5f},                 // push_t_lip
    {18, 512, A::mouthShrugLower, kNone},                               // depress_chin (chin up)
    {19, 1024, A::eyeBlinkLeft, A::eyeWideLeft},                        // close_t_l_eyelid (IRISD)
    {20, 1024, A::eyeBlinkRight, A::eyeWideRight},                      // close_t_r_eyelid
    {21, 512, A::eyeSquintLeft, kNone},                                 // close_b_l_eyelid
    {22, 512, A::eyeSquintRight, kNone},                                // close_b_r_eyelid
    {23, 52360, A::eyeLookOutLeft, A::eyeLookInLeft},                   // yaw_l_eyeball (AU)
    {24, 52360, A::eyeLookInRight, A::eyeLookOutRight},                 // yaw_r_eyeball
    {25, 52360, A::eyeLookDownLeft, A::eyeLookUpLeft},                  // pitch_l_eyeball
    {26, 52360, A::eyeLookDownRight, A::eyeLookUpRight},                // pitch_r_eyeball
    {31, 512, A::browInnerUp, A::browDownLeft, 0.5f},                   // raise_l_i_eyebrow (ENS)
    {32, 512, A::browInnerUp, A::browDownRight, 0.5f},                  // raise_r_i_eyebrow
    {33, 512, A::browOuterUpLeft, A::browDownLeft, 0.5f},               // raise_l_m_eyebrow
    {34, 512, A::browOuterUpRight, A::browDownRight, 0.5f},             // raise_r_m_eyebrow
    {35, 512, A::browOuterUpLeft, A::browDownLeft, 0.5f},               // raise_l_o_eyebrow
    {36, 512, A::browOuterUpRight, A::browDownRight, 0.5f},             // raise_r_o_eyebrow
    {37, 256, A::browDownLeft, kNone, 0.5f},                            // squeeze_l_eyebrow (ES)
    {38, 256, A::browDownRight, kNone, 0.5f},                           // squeeze_r_eyebrow
    {39, 256, A::cheekPuff, kNone, 0.5f},                               // puff_l_cheek (ES)
    {40, 256, A::cheekPuff, kNone, 0.5f},                               // puff_r_cheek
    {41, 256, A::cheekSquintLeft, kNone},                               // lift_l_cheek (ENS)
    {42, 256, A::cheekSquintRight, kNone},                              // lift_r_cheek
    {45, 512, A::tongueOut, kNone},                                     // thrust_tongue_tip
    {51, 512, kNone, A::mouthUpperUpLeft, 0.5f},                        // lower_t_midlip_o
    {52, 512, A::mouthShrugLower, A::mouthLowerDownLeft, 0.5f},         // raise_b_midlip_o
    {53, 512, A::mouthStretchLeft, A::mouthPucker},                     // stretch_l_cornerlip_o
    {54, 512, A::mouthStretchRight, A::mouthPucker},                    // stretch_r_cornerlip_o
    {55, 512, kNone, A::mouthUpperUpLeft},                              // lower_t_lip_lm_o
    {56, 512, kNone, A::mouthUpperUpRight},                             // lower_t_lip_rm_o
    {57, 512, A::mouthShrugLower, A::mouthLowerDownLeft, 0.5f},         // raise_b_lip_lm_o
    {58, 512, A::mouthShrugLower, A::mouthLowerDownRight, 0.5f},        // raise_b_lip_rm_o
    {59, 512, A::mouthSmileLeft, A::mouthFrownLeft},                    // raise_l_cornerlip_o
    {60, 512, A::mouthSmileRight, A::mouthFrownRight},                  // raise_r_cornerlip_o
    {61, 256, A::noseSneerLeft, kNone, 0.5f},                           // stretch_l_nose
    {62, 256, A::noseSneerRight, kNone, 0.5f},                          // stretch_r_nose
    {63, 256, A::noseSneerLeft, kNone, 1.0f},                           // raise_nose (both, below)
};

const FapRow* findRow(int fap) {
  for (const FapRow& r : kFaps)
    if (r.fap == fap) return &r;
  return nullptr;
}

}  // namespace

bool isMappedFap(int fap) { return findRow(fap) != nullptr; }

bool addFap(int fap, double value, float weight01, FaceWeights& out) {
  const FapRow* row = findRow(fap);
  if (!row) return false;
  if (!std::isfinite(value) || value == 0.0) return true;
  const A shape = value > 0 ? row->positive : row->negative;
  if (shape == kNone) return true;
  const float w = static_cast<float>(std::fmin(std::fabs(value) / row->full_fapu, 1.0)) * row->share * weight01;
  out.arkit[index(shape)] += w;
  // The midlip FAPs and raise_nose move a centre feature: drive the right-side twin too.
  if (fap == 63) out.arkit[index(A::noseSneerRight)] += w;
  if ((fap == 4 || fap == 51) && shape == A::mouthUpperUpLeft) out.arkit[index(A::mouthUpperUpRight)] += w;
  if ((fap == 5 || fap == 52) && shape == A::mouthLowerDownLeft) out.arkit[index(A::mouthLowerDownRight)] += w;
  return true;
}

}  // namespace anima::face
