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

std::string range_text(int first, int last) {
  return std::to_string(first) + ":" + std::to_string(last);
}

// The same rule as `penmime set add`: ranges of one clip within one module
// may share a boundary frame but not overlap.
void check_range(MotionSetDb& set, int64_t clip_id, ModuleKind module, int first, int last,
                 int64_t except_example) {
  if (first < 0 || last <= first)
    throw SetEditError("range " + range_text(first, last) + ": the first frame must come first");
  const std::vector<ClipRecord> clips = set.clips();
  const auto clip = std::find_if(clips.begin(), clips.end(),
                                 [&](const ClipRecord& c) { return c.id == clip_id; });
  if (clip == clips.end()) throw SetEditError("no clip with id " + std::to_string(clip_id));
  if (last >= clip->frame_count)
    throw SetEditError("range " + range_text(first, last) + " is past the last frame of clip '" +
                       clip->name + "' (" + std::to_string(clip->frame_count - 1) + ")");
  for (const ExampleRecord& e : set.examples())
    if (e.id != except_example && e.clip_id == clip_id && e.module == module &&
        first < e.last_frame && e.first_frame < last)
      throw SetEditError("range " + range_text(first, last) + " overlaps example '" + e.name + "'");
}

void store_computed_parameters(MotionSetDb& set, const ExampleRecord& e, const Clip& clip) {
  for (const auto& [parameter, value] :
       compute_parameters(clip, e.module, e.first_frame, e.last_frame))
    set.set_parameter(e.id, parameter, value, false);
}

void update_example_row(MotionSetDb& set, const ExampleRecord& e) {
  set.db()
      .prepare("UPDATE example SET module_id = ?, first_frame = ?, last_frame = ? WHERE id = ?")
      .bind(1, set.module_id(e.module))
      .bind(2, static_cast<int64_t>(e.first_frame))
      .bind(3, static_cast<int64_t>(e.last_frame))
      .bind(4, e.id)
      .run();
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
            ExampleRecord e = existing(set, example);
            check_range(set, e.clip_id, e.module, first_frame, last_frame, e.id);
            const Clip clip = set.load_clip(e.clip_id);
            // Keyframes the author placed stay where they are, unless the range no longer holds
            // them.
            std::vector<ClipKeyframe> keyframes = set.keyframes(e.id);
            std::erase_if(keyframes, [&](const ClipKeyframe& k) {
              return k.frame < first_frame || k.frame > last_frame;
            });
            e.first_frame = first_frame;
            e.last_frame = last_frame;
            Transaction transaction(set.db());
            update_example_row(set, e);
            set.replace_keyframes(e.id, keyframes);
            store_computed_parameters(set, e, clip);
            transaction.commit();
          }};
}

Edit set_module(const std::string& example, ModuleKind module) {
  return {"module of " + example, false, [=](MotionSetDb& set) {
            ExampleRecord e = existing(set, example);
            check_range(set, e.clip_id, module, e.first_frame, e.last_frame, e.id);
            const Clip clip = set.load_clip(e.clip_id);
            e.module = module;
            const std::vector<Parameter>& kept = module_parameters(module);
            Transaction transaction(set.db());
            update_example_row(set, e);
            // Another module has other parameters and another keyframe sequence.
            for (const ParameterRecord& p : set.parameters(e.id))
              if (std::find(kept.begin(), kept.end(), p.name) == kept.end())
                set.db()
                    .prepare("DELETE FROM parameter WHERE example_id = ? AND name = ?")
                    .bind(1, e.id)
                    .bind(2, parameter_name(p.name))
                    .run();
            set.replace_keyframes(e.id, propose_keyframes(module, set.contacts(e.clip_id),
                                                          e.first_frame, e.last_frame));
            store_computed_parameters(set, e, clip);
            transaction.commit();
          }};
}

Edit add_example(int64_t clip_id, ModuleKind module, int first_frame, int last_frame,
                 const std::string& name) {
  return {"add example " + name, false, [=](MotionSetDb& set) {
            if (name.empty()) throw SetEditError("an example needs a name");
            if (set.find_example(name))
              throw SetEditError("an example named '" + name + "' already exists");
            check_range(set, clip_id, module, first_frame, last_frame, 0);
            const Clip clip = set.load_clip(clip_id);
            Transaction transaction(set.db());
            const int64_t id = set.insert_example(name, module, clip_id, first_frame, last_frame);
            set.replace_keyframes(
                id, propose_keyframes(module, set.contacts(clip_id), first_frame, last_frame));
            store_computed_parameters(set, existing(set, name), clip);
            transaction.commit();
          }};
}

Edit delete_example(const std::string& example) {
  return {"delete " + example, false, [=](MotionSetDb& set) {
            const ExampleRecord e = existing(set, example);
            Transaction transaction(set.db());
            // Its keyframes and parameters go with it (ON DELETE CASCADE).
            set.db().prepare("DELETE FROM example WHERE id = ?").bind(1, e.id).run();
            transaction.commit();
          }};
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
