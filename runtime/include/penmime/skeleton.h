#pragma once
// A joint hierarchy: names, parents and rest offsets, stored as contiguous
// arrays indexed by joint. Parents always precede their children, so a single
// forward pass over the arrays visits the hierarchy top-down.

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

namespace penmime {

struct Skeleton {
  std::vector<std::string> names;
  std::vector<int> parents;                   // -1 for joint 0, the root
  std::vector<Eigen::Vector3f> rest_offsets;  // local translation in the parent's frame

  int joint_count() const { return static_cast<int>(names.size()); }
  // Index of the joint called `name`, or -1.
  int find(std::string_view name) const;
  // Number of direct children of `joint`.
  int child_count(int joint) const;
  // True when `ancestor` is above `joint` in the hierarchy (either may be -1: false).
  bool descends_from(int joint, int ancestor) const;
  // True when parents[j] < j for every joint and joint 0 is the only root.
  bool is_topologically_sorted() const;
};

}  // namespace penmime
