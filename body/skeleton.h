// The runtime skeleton: joint names, parents in depth-first order, rest pose.
//
// Joints are ordered so that parents[i] < i (roots have -1): local-to-model is one forward pass
// and a subtree is a contiguous range. This is the interface between the character loader and
// body/: the realizer fills a Skeleton from whatever file it read.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "body/transform.h"

namespace anima::body {

inline constexpr int kMaxJoints = 32767;  // parents are int16

struct Skeleton {
  std::vector<std::string> names;       // one per joint
  std::vector<std::int16_t> parents;    // parents[i] < i, or -1 for a root
  std::vector<Transform> rest_local;    // rest pose, each joint relative to its parent

  int numJoints() const { return static_cast<int>(parents.size()); }
};

enum class SkeletonError : unsigned char {
  kOk,
  kSizeMismatch,     // names, parents and rest_local differ in length
  kTooManyJoints,    // more than kMaxJoints
  kParentNotBefore,  // parents[i] >= i or < -1: not depth-first order
  kDuplicateName,
  kNotFinite,        // a rest transform holds NaN or infinity
};

struct SkeletonCheck {
  SkeletonError error = SkeletonError::kOk;
  int joint = -1;  // the first joint at fault
  explicit operator bool() const { return error == SkeletonError::kOk; }
};

SkeletonCheck validate(const Skeleton& skeleton);

// Index of the joint called `name`, or -1. Linear; for set-up code, not per frame.
int findJoint(const Skeleton& skeleton, std::string_view name);

// Depth-first (pre-order) permutation of an arbitrary forest: parents_any_order[i] is the parent
// of joint i (-1 root). Writes into out_order the old index of each new slot; children keep
// their relative order. Returns false on a cycle or an out-of-range parent.
bool depthFirstOrder(std::span<const int> parents_any_order, std::vector<int>& out_order);

// True when `ancestor` is `joint` or one of its ancestors.
bool isAncestor(const Skeleton& skeleton, int ancestor, int joint);

}  // namespace anima::body
