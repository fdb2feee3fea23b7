#pragma once
// Recognising body parts from joint names, across the conventions of the
// files penmime reads: "LeftHip"/"RightHip" and "LHipJoint" (CMU),
// "UpperLeg_L"/"UpperLeg_R" (Bandai-Namco), "UpperLeg.L" (Blender, glTF).

#include <string>
#include <utility>
#include <vector>

#include "penmime/skeleton.h"

namespace penmime {

// Pairs (left joint, right joint) whose names differ only by the side marker.
std::vector<std::pair<int, int>> left_right_pairs(const Skeleton& skeleton);

// Joints whose lower-cased name contains any of `parts`.
std::vector<int> joints_named_like(const Skeleton& skeleton, const std::vector<std::string>& parts);

// True when the skeleton uses CMU's joint names (LHipJoint, lowerback).
bool has_cmu_names(const Skeleton& skeleton);

}  // namespace penmime
