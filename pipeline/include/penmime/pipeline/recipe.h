#pragma once
// A recipe (`penmime build RECIPE.json --data DIR -o SET.pmset.sqlite`): a
// whole motion set described in JSON, built from mocap a user downloads.
//
//   {
//     "name": "bandai-normal",
//     "config": {"speed_gain": 0.02},
//     "examples": [
//       {"file": "bandai-1/dataset-1_walk_normal_001.bvh",   relative to --data
//        "module": "locomotion",
//        "segment": "cycle",          optional: "cycle" (the middle gait cycle),
//                                     "cycles" (every cycle); or
//        "range": [10, 80],           optional: inclusive frames (default: the whole clip)
//        "clip": "Walking",           optional: one clip of a file holding several
//        "name": "walk",              optional: the example's name
//        "parameters": {"tilt": 0},   optional: manual values
//        "root_motion": "auto",       optional: auto | keep | from-feet (in_place_travel.h)
//        "units": 0.01, "up": "+y", "forward": "+z"}   optional: override detection
//     ],
//     "borrow": [                     optional: modules the data lacks (set_borrow.h)
//       {"from": "studio",            the built-in studio set, or a .pmset.sqlite
//                                     file relative to --data
//        "module": "jump",
//        "map": {"target": {"left_toe": null}}}   optional: joint-map override
//     ]
//   }

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "penmime/pipeline/set_edits.h"

namespace penmime {

struct RecipeExample {
  std::string file;  // relative to the data folder
  AddRequest add;    // everything but the file's full path
  std::map<std::string, double> parameters;
};

struct RecipeBorrow {
  std::string from;  // "studio", or a set file relative to the data folder
  ModuleKind module = ModuleKind::jump;
  std::string map;   // {"source": ..., "target": ...} as JSON text, or ""
};

struct Recipe {
  std::string name;
  std::map<std::string, double> config;
  std::vector<RecipeExample> examples;
  std::vector<RecipeBorrow> borrows;  // applied after the examples, in order
};

// Throws ImportError: "path:line: reason" for JSON syntax, "path: examples[2].module:
// unknown module 'walk' (...)" for content.
Recipe read_recipe(const std::string& path);
// The same for recipe text already in memory; `path` names it in messages and
// gives the set's default name.
Recipe parse_recipe(std::string_view text, const std::string& path);

// Builds the set under a temporary name and renames it to `output` when
// complete, so a failure or a kill leaves no partial set. Refuses an existing
// `output` unless `replace`. Returns the warnings of the imports ("FILE: warning").
std::vector<std::string> build_set(const Recipe& recipe, const std::string& data_dir,
                                   const std::string& output, bool replace,
                                   const Progress& progress = {});

}  // namespace penmime
