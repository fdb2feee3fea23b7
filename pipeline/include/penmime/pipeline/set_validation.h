#pragma once
// `penmime set validate`: everything that keeps a set from exporting or from
// blending well, each problem naming the example and, where it has one, the frame.

#include <string>
#include <vector>

#include "penmime/pipeline/motion_set_db.h"

namespace penmime {

struct SetProblem {
  std::string example;  // empty for a problem of the whole set or module
  double frame = -1;    // clip frame where it shows, -1 for none
  std::string message;
};

struct ModuleCheck {
  ModuleKind module = ModuleKind::locomotion;
  std::vector<KeyframeKind> sequence;  // the module's keyframe sequence
  // Leave-one-out blend error per example, metres (NaN with fewer than 3 examples).
  std::vector<std::pair<std::string, double>> leave_one_out;
};

struct Validation {
  std::vector<SetProblem> problems;
  std::vector<ModuleCheck> modules;
  bool ok() const { return problems.empty(); }
};

Validation validate_set(MotionSetDb& set);

// "EXAMPLE: frame F: MESSAGE", as `set validate` prints a problem.
std::string problem_text(const SetProblem& p);

}  // namespace penmime
