// MPEG-4 facial animation parameters (ISO/IEC 14496-2, FAPs 3-68) onto ARKit channels, for FML
// `<fap type=N value=V>`. Only the FAPs that move the face are mapped; head rotation (48-50), ears
// (65-68), pupils (29-30), eyeball thrust (27-28) and the high-level FAPs 1 (viseme) and 2
// (expression), which need two selectors and a blend that one value cannot carry, are not.
#pragma once

#include "face/channels.h"

namespace anima::face {

// Adds FAP `fap` (1..68) at `value` (FAP units, signed as the standard's positive direction) times
// weight01 (ratio in [0,1]) to `out`. Normalisation: each FAP has a full-scale magnitude in FAPU,
// the displacement at which its ARKit shape reaches 1 (open_jaw: 1024 FAPU = one mouth-nose
// separation; eyelids: 1024 FAPU = one iris diameter, a fully closed lid; brows: 512 FAPU = half an
// eye-nose separation; lip corners and lips: 512 FAPU; cheeks, brow squeeze: 256 FAPU; eyeballs:
// 52360 angle units = 30 degrees). weight = min(|value| / full_scale, 1); the sign picks the shape
// (raise_l_cornerlip > 0 smiles, < 0 frowns). Returns false, leaving `out` untouched, for a FAP
// this module does not map. Does not clamp the sum.
bool addFap(int fap, double value, float weight01, FaceWeights& out);

// True when addFap maps `fap`.
bool isMappedFap(int fap);

}  // namespace anima::face
