// Skeleton validation and depth-first ordering (the ozz-animation runtime layout: parents before
// children, one parent index per joint).
#include "body/skeleton.h"

#include <cmath>
#include <unordered_set>

namespace anima::body {

namespace {

bool finite(const Transform& t) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(t.translation[i]) || !std::isfinite(t.scale[i])) return false;
  }
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(t.rotation[i])) return false;
  }
  return true;
}

}  // namespace

SkeletonCheck validate(const Skeleton& s) {
  const std::size_t n = s.parents.size();
  if (s.names.size() != n || s.rest_local.size() != n) return {SkeletonError::kSizeMismatch, -1};
  if (n > static_cast<std::size_t>(kMaxJoints)) return {SkeletonError::kTooManyJoints, -1};
  std::unordered_set<std::string_view> seen;
  for (std::size_t i = 0; i < n; ++i) {
    const int p = s.parents[i];
    if (p < -1 || p >= static_cast<int>(i)) return {SkeletonError::kParentNotBefore, int(i)};
    if (!seen.insert(s.names[i]).second) return {SkeletonError::kDuplicateName, int(i)};
    if (!finite(s.rest_local[i])) return {SkeletonError::kNotFinite, int(i)};
  }
  return {};
}

int findJoint(const Skeleton& s, std::string_view name) {
  for (std::size_t i = 0; i < s.names.size(); ++i) {
    if (s.names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

bool depthFirstOrder(std::span<const int> parents, std::vector<int>& out_order) {
  const int n = static_cast<int>(parents.size());
  out_order.clear();
  // Children lists in original order (first_child / next_sibling, filled back to front).
  std::vector<int> first(n, -1), next(n, -1);
  for (int i = n - 1; i >= 0; --i) {
    const int p = parents[i];
    if (p < -1 || p >= n || p == i) return false;
    if (p >= 0) {
      next[i] = first[p];
      first[p] = i;
    }
  }
  std::vector<int> stack;
  for (int r = n - 1; r >= 0; --r) {
    if (parents[r] == -1) stack.push_back(r);
  }
  while (!stack.empty()) {
    const int j = stack.back();
    stack.pop_back();
    out_order.push_back(j);
    if (static_cast<int>(out_order.size()) > n) return false;
    // Push children in reverse so that the first child is visited first.
    std::vector<int> kids;
    for (int c = first[j]; c != -1; c = next[c]) kids.push_back(c);
    for (auto it = kids.rbegin(); it != kids.rend(); ++it) stack.push_back(*it);
  }
  return static_cast<int>(out_order.size()) == n;  // joints on a cycle are never reached
}

bool isAncestor(const Skeleton& s, int ancestor, int joint) {
  while (joint >= 0) {
    if (joint == ancestor) return true;
    joint = s.parents[static_cast<std::size_t>(joint)];
  }
  return false;
}

}  // namespace anima::body
