#pragma once
// The timeline JSON of a realized run (DESIGN.md, Realized output):
// {"anima":"timeline/1","fps":30,"duration":s,"bones":{VRM_NAME:{"rotation":[[x,y,z,w],...]}},
//  "morphs":{TARGET:[w,...]},"visemes":[{"time":s,"viseme":V},...],"feedback":[{"time":s,"line":"<...>"},...]}
// Rotations are the joints' local rotations (parent space), frame i at i / fps; morph weights are
// the largest over the meshes that have the target. Numbers have 6 decimals, so the output is
// deterministic.

#include <string>
#include <vector>

#include "character/character.h"
#include "realizer/feedback.h"
#include "realizer/realize.h"

namespace anima::realizer {

std::string timelineJson(const Realized& realized, const character::Character& character,
                         const std::vector<FeedbackEvent>& feedback);

}  // namespace anima::realizer
