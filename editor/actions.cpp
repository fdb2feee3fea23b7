#include "actions.h"

#include <algorithm>

#include "penmime/pipeline/example_parameters.h"
#include "penmime/pipeline/keyframes.h"

namespace penmime::editor {
namespace {

ExampleRecord existing(MotionSetDb& set, const std::string& name) {
  const std::optional<ExampleRecord> e = set.find_example(name);
  if (!e) throw SetEditError("no example named '" + name + "'");
  return *e;
}

// Applies `change` to a copy of the example's keyframes and stores them through the pipeline.
Edit keyframe_edit(std::string name, const std::string& example,
                   std::function<void(std::vector<ClipKeyframe>&)> change) {
  return {std::move(name), false, [example, change](MotionSetDb& set) {
            std::vector<ClipKeyframe> keyframes = set.keyframes(existing(set, example).id);
            change(keyframes);
            set_keyframes(set, example, keyframes);
          }};
}

void check_index(const std::vector<ClipKeyframe>& keyframes, int index) {
  if (index < 0 || index >= static_cast<int>(keyframes.size()))
    throw SetEditError("no keyframe " + std::to_string(index));
}

}  // namespace

Edit set_range(const std::string& example, int first_frame, int last_frame) {
  return {"range of " + example, false, [=](MotionSetDb& set) {
            set_example_range(set, example, {first_frame, last_frame});
          }};
}

Edit set_module(const std::string& example, ModuleKind module) {
  return {"module of " + example, false,
          [=](MotionSetDb& set) { set_example_module(set, example, module); }};
}

Edit add_example(int64_t clip_id, ModuleKind module, int first_frame, int last_frame,
                 const std::string& name) {
  return {"add example " + name, false, [=](MotionSetDb& set) {
            penmime::add_example(set, name, module, clip_id, {first_frame, last_frame});
          }};
}

Edit delete_example(const std::string& example) {
  return {"delete " + example, false,
          [=](MotionSetDb& set) { penmime::delete_example(set, example); }};
}

Edit move_keyframe(const std::string& example, int index, double frame) {
  return keyframe_edit("move keyframe of " + example, example,
                       [=](std::vector<ClipKeyframe>& keyframes) {
                         check_index(keyframes, index);
                         keyframes[index].frame = frame;
                       });
}

Edit add_keyframe(const std::string& example, const ClipKeyframe& keyframe) {
  return keyframe_edit(
      "add keyframe to " + example, example, [=](std::vector<ClipKeyframe>& keyframes) {
        const auto at =
            std::upper_bound(keyframes.begin(), keyframes.end(), keyframe.frame,
                             [](double f, const ClipKeyframe& k) { return f < k.frame; });
        keyframes.insert(at, keyframe);
      });
}

Edit delete_keyframe(const std::string& example, int index) {
  return keyframe_edit("delete keyframe of " + example, example,
                       [=](std::vector<ClipKeyframe>& keyframes) {
                         check_index(keyframes, index);
                         keyframes.erase(keyframes.begin() + index);
                       });
}

Edit auto_mark(const std::optional<std::string>& example) {
  return {"auto-mark " + example.value_or("all examples"), false,
          [=](MotionSetDb& set) { mark_keyframes_from_contacts(set, example); }};
}

Edit set_parameter(const std::string& example, Parameter parameter, double value) {
  return {std::string(parameter_name(parameter)) + " of " + example, false, [=](MotionSetDb& set) {
            set_manual_parameter(set, example, std::string(parameter_name(parameter)), value);
          }};
}

Edit clear_parameter(const std::string& example, Parameter parameter) {
  return {"computed " + std::string(parameter_name(parameter)) + " of " + example, false,
          [=](MotionSetDb& set) {
            clear_manual_parameter(set, example, std::string(parameter_name(parameter)));
          }};
}

Edit import_clips(const AddRequest& request, Progress progress) {
  const std::string what = request.files.size() == 1
                               ? request.files.front()
                               : std::to_string(request.files.size()) + " files";
  return {"import " + what, true, [=](MotionSetDb& set) { add_to_set(set, request, progress); }};
}

Edit analyze() {
  return {"analyze", false, [](MotionSetDb& set) { analyze_set(set); }};
}

}  // namespace penmime::editor
