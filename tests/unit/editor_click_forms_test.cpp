// penmime-editor's dialogs and forms clicked as a person would (input
// scripts under Xvfb, editor_clicks.h): File > Open, the import form and its
// browser, the pen panel's trace Save and Load, auto-mark, and the
// parameter-space plot's axis combos. Each checks what the control did, in
// the state reports or in the files on disk.

#include <cmath>
#include <filesystem>
#include <fstream>

#include "editor_clicks.h"
#include "penmime/pen_trace.h"
#include "penmime/pipeline/motion_set_db.h"
#include "penmime/pipeline/set_edits.h"

namespace penmime {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<std::string> names_of(const json& list) {
  std::vector<std::string> out;
  for (const json& item : list) out.push_back(item["name"]);
  return out;
}

bool holds(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

TEST_F(EditorClicks, FileOpenOpensAPickedOrTypedSetAndNotOverUnsavedEdits) {
  // Another set beside the studio copy, told apart by a missing example.
  const std::string other = (dir_ / "other.pmset.sqlite").string();
  fs::copy_file(set_, other);
  {
    MotionSetDb db = MotionSetDb::open(other, true);
    delete_example(db, "walk_slow");
  }
  click(3, "Menu/File");
  click(7, "File/Open...");
  state(10, "dialog");
  click(12, "Open/entry other.pmset.sqlite");  // the browser starts in the working folder
  click(15, "Open/Open");
  state(19, "picked");
  click(21, "Menu/File");
  click(25, "File/Open...");
  type_into(29, "Open/path", set_);  // Enter opens
  state(37, "typed");
  // An unsaved edit: Open is greyed out, so a click on it opens no dialog.
  click(39, "Viewport/Clips");
  click(42, row("Examples/example walk_slow"));
  type_into(45, "Examples/parameter speed", "0.65");
  click(53, "Menu/File");
  click(57, "File/Open...");
  state(61, "dirty");
  const EditorRun r = play();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.at.size(), 4u) << r.output;
  EXPECT_TRUE(r.at.at("dialog")["widgets"].contains("Open/entry studio.pmset.sqlite"))
      << "the browser lists the sets of the working folder";
  const json& picked = r.at.at("picked")["document"];
  EXPECT_EQ(fs::path(picked["path"].get<std::string>()).filename(), "other.pmset.sqlite")
      << r.at.at("picked")["status"];
  EXPECT_TRUE(example_in(r.at.at("picked"), "walk_slow").is_null()) << "the other set's examples";
  EXPECT_FALSE(r.at.at("picked")["widgets"].contains("Open/Open")) << "the dialog closed";
  EXPECT_EQ(r.at.at("typed")["document"]["path"], set_) << r.at.at("typed")["status"];
  EXPECT_FALSE(example_in(r.at.at("typed"), "walk_slow").is_null());
  const json& dirty = r.at.at("dirty");
  EXPECT_TRUE(dirty["document"]["dirty"].get<bool>()) << dirty["status"];
  EXPECT_FALSE(dirty["widgets"].contains("Open/path")) << "no Open over unsaved edits";
  EXPECT_EQ(dirty["document"]["path"], set_);
}

// `from`, a clip file of the studio set, copied as `name` with a different
// content (a trailing line), so that the set takes it as a new clip.
std::string clip_copy(const fs::path& dir, const std::string& from, const std::string& name) {
  const fs::path to = dir / name;
  fs::copy_file(fs::path(PENMIME_STUDIO_CLIPS) / from, to);
  std::ofstream(to, std::ios::app) << "\n";
  return to.string();
}

TEST_F(EditorClicks, TheImportFormImportsATypedFileAndBrowsedOnes) {
  const std::string typed = clip_copy(dir_, "stand.bvh", "stand_typed.bvh");
  clip_copy(dir_, "stand_duck.bvh", "stand_browsed.bvh");
  click(3, "Viewport/Clips");
  type_into(5, "Clips/path", typed);
  click(12, "Clips/module");
  click(16, "Clips/module/standing");
  click(19, "Clips/Import");
  state(50, "typed");
  click(52, "Clips/Browse...");
  state(56, "browser");
  click(58, "Import clips/entry stand_browsed.bvh");
  click(61, "Import clips/module");
  click(65, "Import clips/module/clips only");
  state(67, "clips only");
  click(68, "Import clips/Import");
  state(100, "browsed");
  at(102, {{"key", "ctrl+s"}});
  state(105, "saved");
  const EditorRun r = play("1600x1000");  // the module list opens whole below the dialog's combo
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.at.size(), 5u) << r.output;
  EXPECT_EQ(r.at.at("clips only")["import_module"], "clips only");
  const json& after_typed = r.at.at("typed");
  EXPECT_TRUE(holds(names_of(after_typed["document"]["clips"]), "stand_typed"))
      << after_typed["status"];
  const json example = example_in(after_typed, "stand_typed");
  ASSERT_FALSE(example.is_null()) << "the module combo made an example of the clip";
  EXPECT_EQ(example["module"], "standing");
  EXPECT_EQ(after_typed["document"]["undo"].get<std::string>().rfind("import ", 0), 0u);
  EXPECT_TRUE(r.at.at("browser")["widgets"].contains("Import clips/entry stand_typed.bvh"))
      << "the browser lists the clip files of the working folder";
  const json& after_browsed = r.at.at("browsed");
  EXPECT_TRUE(holds(names_of(after_browsed["document"]["clips"]), "stand_browsed"))
      << after_browsed["status"];
  EXPECT_TRUE(example_in(after_browsed, "stand_browsed").is_null()) << "clips only";
  EXPECT_FALSE(r.at.at("saved")["document"]["dirty"].get<bool>());
  MotionSetDb saved = MotionSetDb::open(set_, false);
  EXPECT_TRUE(saved.find_clip("stand_typed").has_value());
  EXPECT_TRUE(saved.find_clip("stand_browsed").has_value());
  EXPECT_TRUE(saved.find_example("stand_typed").has_value());
}

TEST_F(EditorClicks, ThePenPanelSavesAPerformanceAsATraceAndLoadsOne) {
  const std::string trace = (dir_ / "stroke.pen.csv").string();
  click(5, "Pen/Record");
  drag(10, "Viewport/view", {0.5, 0.8}, {0.5, 0.2}, 100);
  click(150, "Pen/Stop");
  state(153, "stopped");
  type_into(155, "Pen/trace path", trace);
  click(162, "Pen/Save");
  state(165, "saved");
  const EditorRun recorded = play();
  ASSERT_EQ(recorded.exit_code, 0) << recorded.output;
  ASSERT_EQ(recorded.at.size(), 2u) << recorded.output;
  const PenTraceResult written = read_pen_trace(trace);
  ASSERT_TRUE(written) << written.error << "; " << recorded.at.at("saved")["status"];
  const size_t samples = recorded.at.at("stopped")["performance_samples"];
  EXPECT_GT(samples, 100u);
  EXPECT_EQ(written.samples.size(), samples) << "every recorded sample saved";

  // A fresh editor: a file that is not there is refused, the saved one replays.
  script_.clear();
  state(3, "start");
  type_into(5, "Pen/trace path", (dir_ / "absent.pen.csv").string());
  click(12, "Pen/Load");
  state(15, "refused");
  type_into(17, "Pen/trace path", trace);
  click(24, "Pen/Load");
  state(27, "loaded");
  state(160, "replayed");
  const EditorRun r = play();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.at.size(), 4u) << r.output;
  EXPECT_EQ(r.at.at("refused")["pen_source"], "mouse");
  EXPECT_NE(r.at.at("refused")["status"].get<std::string>().find("absent.pen.csv"),
            std::string::npos)
      << r.at.at("refused")["status"];
  const json& loaded = r.at.at("loaded");
  EXPECT_EQ(loaded["pen_source"], "replay") << loaded["status"];
  EXPECT_EQ(loaded["performance_samples"], samples) << "the trace is the performance now";
  const auto ground = [&](const std::string& report) {
    const json& g = r.at.at(report)["figure"]["ground_position"];
    return std::array<double, 2>{g[0].get<double>(), g[1].get<double>()};
  };
  EXPECT_GT(ground("replayed")[1] - ground("start")[1], 0.5) << "the replayed stroke walks";
}

// The keyframes of every example, by name, as the pipeline proposes them
// from contacts (`penmime set mark`) on a copy of `set`.
std::map<std::string, std::vector<ClipKeyframe>> proposed_keyframes(const fs::path& dir,
                                                                    const std::string& set) {
  const std::string copy = (dir / "proposed.pmset.sqlite").string();
  fs::copy_file(set, copy);
  MotionSetDb db = MotionSetDb::open(copy, true);
  mark_keyframes_from_contacts(db, std::nullopt);
  std::map<std::string, std::vector<ClipKeyframe>> out;
  for (const ExampleRecord& e : db.examples()) out[e.name] = db.keyframes(e.id);
  return out;
}

std::vector<double> frames_of(const std::vector<ClipKeyframe>& keyframes) {
  std::vector<double> out;
  for (const ClipKeyframe& k : keyframes) out.push_back(k.frame);
  return out;
}

TEST_F(EditorClicks, AutoMarkProposesKeyframesFromContacts) {
  const auto proposed = proposed_keyframes(dir_, set_);
  click(3, "Viewport/Clips");
  click(5, row("Examples/example walk_slow"));
  click(8, "Timeline/keyframe 0", "right");
  state(11, "deleted");
  click(13, "Timeline/Auto-mark example");
  state(16, "marked");
  // Another example's keyframe gone, then every example marked, and saved.
  click(18, row("Examples/example walk"));
  click(21, "Timeline/keyframe 0", "right");
  state(24, "deleted walk");
  click(26, "Timeline/Auto-mark all");
  state(29, "marked all");
  at(31, {{"key", "ctrl+s"}});
  state(34, "saved");
  const EditorRun r = play();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.at.size(), 5u) << r.output;
  const std::vector<double> slow = frames_of(proposed.at("walk_slow"));
  const std::vector<double> walk = frames_of(proposed.at("walk"));
  ASSERT_GE(slow.size(), 2u);
  EXPECT_EQ(keyframe_frames(r.at.at("deleted")), std::vector<double>(slow.begin() + 1, slow.end()));
  EXPECT_EQ(keyframe_frames(r.at.at("marked")), slow) << r.at.at("marked")["status"];
  EXPECT_EQ(r.at.at("marked")["document"]["undo"], "auto-mark walk_slow");
  EXPECT_EQ(keyframe_frames(r.at.at("deleted walk")).size(), walk.size() - 1);
  EXPECT_EQ(keyframe_frames(r.at.at("marked all")), walk) << r.at.at("marked all")["status"];
  EXPECT_EQ(r.at.at("marked all")["document"]["undo"], "auto-mark all examples");
  MotionSetDb saved = MotionSetDb::open(set_, false);
  for (const ExampleRecord& e : saved.examples())
    EXPECT_EQ(frames_of(saved.keyframes(e.id)), frames_of(proposed.at(e.name))) << e.name;
}

TEST_F(EditorClicks, ThePlotAxisCombosChooseWhatIsPlottedAndDragged) {
  state(3, "start");
  click(4, "Parameter space/module");
  click(8, "Parameter space/module/locomotion");
  state(11, "locomotion");
  click(13, "Parameter space/y");
  click(17, "Parameter space/y/tilt");
  click(20, "Parameter space/x");
  click(24, "Parameter space/x/duck");
  state(27, "chosen");
  // Up the plot is more tilt now; the speed, on no axis, keeps its value.
  drag(28, "Parameter space/plot", {0.1, 0.9}, {0.1, 0.1}, 40);  // from a corner, off the dots
  state(31, "pressed");
  state(60, "dragged");
  click(75, "Parameter space/module");
  click(79, "Parameter space/module/turn_left");
  state(82, "one parameter");
  click(84, "Parameter space/module");
  click(88, "Parameter space/module/locomotion");
  state(91, "back");
  const EditorRun r = play();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.at.size(), 7u) << r.output;
  EXPECT_EQ(r.at.at("start")["plot_axes"], json({"tilt", "bend_stretch"})) << "standing's";
  EXPECT_EQ(r.at.at("locomotion")["plot_axes"], json({"speed", "angle"}));
  EXPECT_EQ(r.at.at("chosen")["plot_axes"], json({"duck", "tilt"}));
  ASSERT_TRUE(r.at.at("pressed").contains("plot_drive")) << "the plot drives the figure";
  ASSERT_TRUE(r.at.at("dragged").contains("plot_drive"));
  const auto driven = [&](const std::string& report, const char* parameter) {
    return r.at.at(report)["plot_drive"]["parameters"][parameter].get<double>();
  };
  EXPECT_GT(driven("dragged", "tilt"), driven("pressed", "tilt") + 1) << "up the y axis: tilt";
  EXPECT_NEAR(driven("dragged", "duck"), driven("pressed", "duck"), 1e-6) << "x (duck) held";
  EXPECT_NEAR(driven("dragged", "speed"), driven("pressed", "speed"), 1e-6)
      << "the speed, on no axis, stays";
  EXPECT_LT(std::abs(driven("dragged", "speed")), 0.3) << "the standing figure's";
  EXPECT_EQ(r.at.at("one parameter")["plot_axes"], json({"angle"}));
  EXPECT_FALSE(r.at.at("one parameter")["widgets"].contains("Parameter space/y"))
      << "a one-parameter module has one axis to choose";
  EXPECT_EQ(r.at.at("back")["plot_axes"], json({"duck", "tilt"})) << "remembered per module";
}

}  // namespace
}  // namespace penmime
