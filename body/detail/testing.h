#pragma once
// For tests only: the body kernels' instruction set switched by hand (body/skinning.h,
// SimdLevel), so that every level can be checked against a reference in one binary.

#include "body/skinning.h"

namespace anima::body::detail {

// Makes later job runs (skinning here, morphs in morph.h) use `level`. False (nothing changes)
// if it is not in availableSimdLevels(). Not synchronised with jobs running on other threads.
bool setSimdLevel(SimdLevel level);

}  // namespace anima::body::detail
