// penmime-editor operated as a person would: input scripts (--input) click,
// drag, scroll and type into the real window under Xvfb, and the state
// reports they ask for say what each control did to the view and the set;
// the saved set and the exported package are read back from disk.

#include <cmath>
#include <iostream>

#include "editor_clicks.h"
#include "penmime/package.h"
#include "penmime/pipeline/motion_set_db.h"
#include "test_support.h"

namespace penmime {
namespace {

using nlohmann::json;

TEST_F(EditorClicks, TheViewportToolbarSwitchesModeSourceAndFollow) {
  state(3, "start");
  click(5, "Viewport/Clips");
  state(8, "clips");
  click(10, "Viewport/Pen preview");
  state(13, "pen");
  click(15, "Viewport/source");
  click(20, "Viewport/source/Gamepad");
  state(24, "gamepad");
  click(26, "Viewport/source");
  click(30, "Viewport/source/Mouse");
  click(34, "Viewport/follow");
  state(37, "unfollowed");
  const EditorRun r = play();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.at.size(), 5u) << r.output;
  EXPECT_EQ(r.at.at("start")["mode"], "pen preview");
  EXPECT_TRUE(r.at.at("start")["follow"].get<bool>());
  EXPECT_EQ(r.at.at("clips")["mode"], "clips") << "the Clips radio button takes the click";
  EXPECT_EQ(r.at.at("pen")["mode"], "pen preview");
  EXPECT_EQ(r.at.at("gamepad")["pen_source"], "gamepad") << "the pen-source combo";
  EXPECT_EQ(r.at.at("unfollowed")["pen_source"], "mouse");
  EXPECT_FALSE(r.at.at("unfollowed")["follow"].get<bool>()) << "the follow checkbox";
}

TEST_F(EditorClicks, TheTimelineScrubsPlaysAndEditsKeyframesWithUndo) {
  // walk_slow: 53 frames, its example 5..43 with keyframes at 5, 24, 43.
  const int n = 53;
  click(3, "Viewport/Clips");
  click(5, row("Examples/example walk_slow"));
  state(8, "selected");
  click(10, timeline_at(14.5, n));
  state(13, "scrubbed");
  click(15, "Timeline/forward");
  click(18, "Timeline/back");
  click(21, "Timeline/back");
  state(24, "stepped");
  click(26, "Timeline/Play");
  state(46, "playing");
  click(48, "Timeline/Play");
  click(51, timeline_at(14.2, n));
  click(54, "Timeline/kind");
  click(58, "Timeline/kind/left_up");
  click(61, "Timeline/Add keyframe here");
  state(64, "added");
  // Keyframe 2 (24) dragged to frame 30, then keyframe 0 (5) deleted.
  at(66, {{"drag", {"Timeline/keyframe 2", timeline_at(30, n, 0.9)}}, {"frames", 8}});
  state(78, "moved");
  click(80, "Timeline/keyframe 0", "right");
  state(83, "deleted");
  at(85, {{"key", "ctrl+z"}});
  state(88, "undone");
  click(90, "Menu/Edit");
  click(94, "Edit/Undo");
  state(97, "undone twice");
  at(99, {{"key", "ctrl+shift+z"}});
  state(102, "redone");
  const EditorRun r = play();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.at.size(), 10u) << r.output;
  const json& selected = r.at.at("selected");
  EXPECT_EQ(selected["mode"], "clips");
  EXPECT_EQ(selected["example"], "walk_slow");
  EXPECT_EQ(selected["clip_frames"], n);
  EXPECT_EQ(keyframe_frames(selected), (std::vector<double>{5, 24, 43}));
  EXPECT_NEAR(r.at.at("scrubbed")["current_frame"].get<double>(), 14.5, 0.2) << "scrubbing";
  EXPECT_NEAR(r.at.at("stepped")["current_frame"].get<double>(), 13, 1e-9) << "+1 -1 -1";
  EXPECT_TRUE(r.at.at("playing")["playing"].get<bool>());
  // Pressed at 26, played from the release at 27 to 46: 19 frames at 60 fps of a 30 fps clip.
  EXPECT_NEAR(r.at.at("playing")["current_frame"].get<double>(), 13 + 9.5, 0.6) << "playing";
  const json& added = r.at.at("added");
  EXPECT_FALSE(added["playing"].get<bool>()) << "paused";
  EXPECT_EQ(keyframe_frames(added), (std::vector<double>{5, 14, 24, 43}));
  EXPECT_EQ(added["document"]["keyframes"][1]["kind"], "left_up");
  EXPECT_TRUE(added["document"]["dirty"].get<bool>());
  EXPECT_EQ(keyframe_frames(r.at.at("moved")), (std::vector<double>{5, 14, 30, 43})) << "drag";
  EXPECT_EQ(keyframe_frames(r.at.at("deleted")), (std::vector<double>{14, 30, 43}))
      << "right-click deletes";
  EXPECT_EQ(keyframe_frames(r.at.at("undone")), (std::vector<double>{5, 14, 30, 43}));
  EXPECT_EQ(keyframe_frames(r.at.at("undone twice")), (std::vector<double>{5, 14, 24, 43}));
  EXPECT_EQ(keyframe_frames(r.at.at("redone")), (std::vector<double>{5, 14, 30, 43}));
}

TEST_F(EditorClicks, ExamplesAreAddedTypedSavedAndDeletedWithUndo) {
  // The clip "walk" (43 frames) gets a turn_left example from frame 10 (no
  // turn_left example uses that clip, so the range is free).
  click(3, "Viewport/Clips");
  click(5, row("Clips/clip walk"));
  for (int k = 0; k < 10; ++k) click(8 + 2 * k, "Timeline/forward");
  click(30, "Examples/new name");
  at(33, {{"text", "walk_turn_test"}});
  click(35, "Examples/new module");
  click(39, "Examples/new module/turn_left");
  click(42, "Examples/Add from here");
  state(45, "added");
  type_into(47, "Examples/parameter angle", "33.5");
  state(55, "typed");
  for (int k = 0; k < 5; ++k) click(57 + 2 * k, "Timeline/forward");
  click(68, "Examples/last = here");
  state(71, "ranged");
  at(73, {{"key", "ctrl+s"}});
  state(76, "saved");
  click(78, "Examples/manual angle");
  state(81, "computed");
  click(83, "Examples/Delete example");
  state(86, "deleted");
  at(88, {{"key", "ctrl+z"}});
  state(91, "undone");
  const EditorRun r = play();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.at.size(), 7u) << r.output;
  const auto example = [&](const std::string& report) {
    return example_in(r.at.at(report), "walk_turn_test");
  };
  const json added = example("added");
  ASSERT_FALSE(added.is_null()) << r.at.at("added")["status"];
  EXPECT_EQ(added["module"], "turn_left");
  EXPECT_EQ(added["first_frame"], 10);
  EXPECT_EQ(added["last_frame"], 42);
  EXPECT_EQ(r.at.at("added")["example"], "walk_turn_test") << "the new example is selected";
  const json& angle = r.at.at("typed")["document"]["parameters"]["angle"];
  EXPECT_DOUBLE_EQ(angle["value"].get<double>(), 33.5) << r.at.at("typed")["status"];
  EXPECT_TRUE(angle["manual"].get<bool>());
  EXPECT_EQ(example("ranged")["last_frame"], 15) << r.at.at("ranged")["status"];
  EXPECT_FALSE(r.at.at("saved")["document"]["dirty"].get<bool>());
  EXPECT_FALSE(r.at.at("computed")["document"]["parameters"]["angle"]["manual"].get<bool>());
  EXPECT_TRUE(example("deleted").is_null());
  EXPECT_FALSE(example("undone").is_null());
  // On disk: the state of the save.
  MotionSetDb saved = MotionSetDb::open(set_, false);
  const std::optional<ExampleRecord> e = saved.find_example("walk_turn_test");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->module, ModuleKind::turn_left);
  EXPECT_EQ(e->first_frame, 10);
  EXPECT_EQ(e->last_frame, 15);
  bool manual = false;
  for (const ParameterRecord& p : saved.parameters(e->id))
    if (p.name == Parameter::angle) manual = p.manual && p.value == 33.5;
  EXPECT_TRUE(manual) << "the typed angle was saved";
}

TEST_F(EditorClicks, FileMenuExportsThePackage) {
  const std::string package = (dir_ / "clicked.pmpkg").string();
  click(3, "Menu/File");
  click(7, "File/Export package...");
  type_into(11, "Export/path", package);
  state(18, "typed");
  click(20, "Export/Export");
  state(24, "exported");
  const EditorRun r = play();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.at.size(), 2u) << r.output;
  EXPECT_EQ(r.at.at("exported")["status"].get<std::string>().rfind("exported " + package, 0), 0u)
      << r.at.at("exported")["status"];
  const PackageLoadResult loaded = load_package_file(package);
  ASSERT_TRUE(loaded.set) << loaded.error;
  size_t examples = 0;
  for (const Module& m : loaded.set->modules) examples += m.examples.size();
  EXPECT_EQ(examples, r.at.at("exported")["document"]["examples"].size());
}

// The selected example's own controls: first = here, the range field, the
// module combo; and Analyze, over the whole set. Each is one undoable edit.
TEST_F(EditorClicks, TheExampleControlsEditTheSelectedExample) {
  // walk_slow: 53 frames, its example 5..43.
  click(3, "Viewport/Clips");
  click(5, row("Examples/example walk_slow"));
  state(8, "selected");
  for (int k = 0; k < 3; ++k) click(10 + 2 * k, "Timeline/forward");
  click(17, "Examples/first = here");
  state(20, "first");
  // The range field holds first and last: aimed at the first.
  click(22, {{"widget", "Examples/range"}, {"at", {0.2, 0.5}}});
  at(24, {{"key", "ctrl+a"}});
  at(26, {{"text", "6"}});
  at(27, {{"key", "enter"}});
  state(30, "range");
  click(32, "Examples/Analyze");
  state(36, "analyzed");
  click(38, "Examples/module");
  click(42, "Examples/module/step_left");
  state(46, "module");
  const EditorRun r = play();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.at.size(), 5u) << r.output;
  const auto example = [&](const std::string& report) {
    return example_in(r.at.at(report), "walk_slow");
  };
  const double here = r.at.at("selected")["current_frame"].get<double>() + 3;
  EXPECT_EQ(example("first")["first_frame"], std::lround(here)) << r.at.at("first")["status"];
  EXPECT_EQ(example("first")["last_frame"], 43);
  EXPECT_EQ(example("range")["first_frame"], 6) << r.at.at("range")["status"];
  EXPECT_EQ(example("module")["module"], "step_left") << r.at.at("module")["status"];
  EXPECT_EQ(r.at.at("analyzed")["status"], "done: analyze");
  EXPECT_TRUE(r.at.at("analyzed")["document"]["dirty"].get<bool>());
}

// File > Save writes the set; File > Quit with unsaved edits asks first:
// Cancel keeps the editor running, Save and quit writes and quits.
TEST_F(EditorClicks, FileMenuSavesAndQuitAsksBeforeLosingEdits) {
  click(3, "Viewport/Clips");
  click(5, row("Examples/example walk_slow"));
  type_into(8, "Examples/parameter speed", "0.65");
  click(16, "Menu/File");
  click(20, "File/Save");
  state(24, "saved");
  type_into(26, "Examples/parameter speed", "0.7");
  click(34, "Menu/File");
  click(38, "File/Quit");
  state(42, "asked");
  click(44, "Unsaved/Cancel");
  state(48, "cancelled");
  click(50, "Menu/File");
  click(54, "File/Quit");
  click(58, "Unsaved/Save and quit");
  state(70, "after quitting");  // never reached: the editor has quit
  const EditorRun r = play();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(r.at.count("saved") && r.at.count("asked") && r.at.count("cancelled")) << r.output;
  EXPECT_FALSE(r.at.at("saved")["document"]["dirty"].get<bool>());
  EXPECT_TRUE(r.at.at("asked")["document"]["dirty"].get<bool>());
  EXPECT_TRUE(r.at.at("cancelled")["document"]["dirty"].get<bool>()) << "Cancel keeps the edit";
  EXPECT_EQ(r.at.count("after quitting"), 0u) << "the editor went on after Save and quit";
  MotionSetDb saved = MotionSetDb::open(set_, false);
  const std::optional<ExampleRecord> e = saved.find_example("walk_slow");
  ASSERT_TRUE(e.has_value());
  double speed = NAN;
  for (const ParameterRecord& p : saved.parameters(e->id))
    if (p.name == Parameter::speed) speed = p.value;
  EXPECT_DOUBLE_EQ(speed, 0.7) << "Save and quit wrote the last edit";
}

// Quit without saving leaves the set on disk as it was.
TEST_F(EditorClicks, QuitWithoutSavingLeavesTheSetAsItWas) {
  const std::string before = test::file_contents(set_);
  click(3, "Viewport/Clips");
  click(5, row("Examples/example walk_slow"));
  type_into(8, "Examples/parameter speed", "0.65");
  state(15, "edited");
  click(17, "Menu/File");
  click(21, "File/Quit");
  click(25, "Unsaved/Quit without saving");
  state(40, "after quitting");
  const EditorRun r = play();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(r.at.count("edited")) << r.output;
  EXPECT_TRUE(r.at.at("edited")["document"]["dirty"].get<bool>()) << r.at.at("edited")["status"];
  EXPECT_EQ(r.at.count("after quitting"), 0u);
  EXPECT_EQ(test::file_contents(set_), before);
}

TEST_F(EditorClicks, AMouseStrokeInTheViewportWalksTheFigureAndRecords) {
  // The viewport's default camera looks along +Z: up the screen is forward.
  // 60 % of the view's height in 100 frames (~190 px/s at 0.25 mm/px: 47 mm/s) is a walk.
  const std::string motion = (dir_ / "stroke.bvh").string();
  state(3, "start");
  click(5, "Pen/Record");
  drag(10, "Viewport/view", {0.5, 0.8}, {0.5, 0.2}, 100);
  state(60, "walking");
  state(111, "released");
  click(150, "Pen/Stop");
  state(153, "stopped");
  type_into(155, "Pen/motion path", motion);
  click(162, "Pen/Export");
  click(165, "Pen/Replay");
  state(168, "replaying");
  const EditorRun r = play();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.at.size(), 5u) << r.output;
  const auto ground = [&](const std::string& report) {
    const json& g = r.at.at(report)["figure"]["ground_position"];
    return std::array<double, 2>{g[0].get<double>(), g[1].get<double>()};
  };
  const auto start = ground("start"), walking = ground("walking"), end = ground("released");
  EXPECT_EQ(r.at.at("walking")["figure"]["module"], "locomotion");
  EXPECT_GT(r.at.at("walking")["figure"]["parameters"]["speed"].get<double>(), 0.4);
  EXPECT_GT(end[1] - start[1], 0.5) << "the figure walked forward (+Z)";
  EXPECT_LT(std::abs(end[0] - start[0]), 0.3 * (end[1] - start[1])) << "straight ahead";
  EXPECT_GT(end[1], walking[1]);
  // The left button drew with the pen: it did not orbit the camera.
  EXPECT_DOUBLE_EQ(r.at.at("released")["camera"]["yaw"].get<double>(),
                   r.at.at("start")["camera"]["yaw"].get<double>());
  EXPECT_TRUE(r.at.at("walking")["recording"].get<bool>());
  EXPECT_FALSE(r.at.at("stopped")["recording"].get<bool>());
  EXPECT_GT(r.at.at("stopped")["performance_samples"].get<int>(), 100);
  EXPECT_EQ(r.at.at("replaying")["pen_source"], "replay");
  std::ifstream bvh(motion);
  std::string first;
  bvh >> first;
  EXPECT_EQ(first, "HIERARCHY") << "the recorded motion exported as BVH";
  std::cout << "[ stroke ] travel " << end[1] - start[1] << " m forward, " << end[0] - start[0]
            << " m sideways; speed mid-stroke "
            << r.at.at("walking")["figure"]["parameters"]["speed"] << " m/s\n";
}

TEST_F(EditorClicks, TheBeginnerBoxIgnoresALightPressThePlainPenDucksUnder) {
  // Three wheel notches: the mouse pen touches at 0.15, a new user's light
  // press; the left button held still in the viewport keeps it down.
  at(5, {{"move", "Viewport/view"}});
  at(6, {{"wheel", 3}});
  drag(8, "Viewport/view", {0.5, 0.5}, {0.5, 0.5}, 90);
  state(90, "plain");
  click(105, "Pen/Beginner");
  state(108, "ticked");
  drag(110, "Viewport/view", {0.5, 0.5}, {0.5, 0.5}, 90);
  state(192, "beginner");
  const EditorRun r = play();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.at.size(), 3u) << r.output;
  const auto duck = [&](const std::string& report) {
    return r.at.at(report)["figure"]["parameters"]["duck"].get<double>();
  };
  const auto root_height = [&](const std::string& report) {
    return r.at.at(report)["figure"]["root"][1].get<double>();
  };
  EXPECT_FALSE(r.at.at("plain")["beginner"].get<bool>());
  EXPECT_TRUE(r.at.at("ticked")["beginner"].get<bool>());
  EXPECT_GT(duck("plain"), 0.04) << "0.4 m of duck per unit of pressure";
  EXPECT_EQ(duck("beginner"), 0);
  EXPECT_GT(root_height("beginner") - root_height("plain"), 0.03) << "the pelvis stays up";
  std::cout << "[ beginner ] light press: duck " << duck("plain") << " m, pelvis "
            << root_height("plain") << " m; with the box ticked " << duck("beginner")
            << " m, pelvis " << root_height("beginner") << " m\n";
}

TEST_F(EditorClicks, TheMKeyTurnsTheMouseIntoAnAbsolutePenThatSendsTheFigure) {
  // In absolute mode the pointer aims at the floor; a click sends the figure
  // there (issue 23 part 1's editor key).
  const json aim = {{"widget", "Viewport/view"}, {"at", {0.7, 0.62}}};
  at(5, {{"move", aim}});
  at(6, {{"key", "m"}});
  state(9, "absolute");
  click(10, aim);
  state(13, "clicked");
  at(14, {{"move", {{"widget", "Viewport/view"}, {"at", {0.5, 0.05}}}}});
  state(460, "arrived");
  at(461, {{"key", "m"}});
  state(463, "relative");
  const EditorRun r = play();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.at.size(), 4u) << r.output;
  const auto pen = [&](const std::string& report) { return r.at.at(report)["figure"]["pen"]; };
  EXPECT_EQ(pen("absolute")["mode"], "absolute");
  ASSERT_TRUE(pen("absolute")["target"].is_array()) << "hovering shows the floor point";
  ASSERT_TRUE(pen("clicked")["goal"].is_array()) << pen("clicked").dump();
  const double gx = pen("clicked")["goal"][0], gz = pen("clicked")["goal"][1];
  EXPECT_NEAR(gx, pen("absolute")["target"][0].get<double>(), 0.05) << "the goal is the aim";
  EXPECT_NEAR(gz, pen("absolute")["target"][1].get<double>(), 0.05);
  EXPECT_GT(std::hypot(gx, gz), 1.0) << "an aim away from the figure";
  const json& ground = r.at.at("arrived")["figure"]["ground_position"];
  const double off = std::hypot(ground[0].get<double>() - gx, ground[1].get<double>() - gz);
  EXPECT_LT(off, 0.15) << "the figure walked to the floor point it was sent to";
  EXPECT_EQ(pen("relative")["mode"], "relative");
  std::cout << "[ absolute ] sent to (" << gx << ", " << gz << ") m, stopped " << off
            << " m from it\n";
}

TEST_F(EditorClicks, DraggingTheParameterSpaceDrivesTheFigure) {
  // The figure stands; the plot is switched to locomotion and dragged near
  // its fast end (x is speed): the figure runs without any pen, then, released,
  // the pen has it again and it comes to rest.
  state(3, "start");
  click(4, "Parameter space/module");
  click(8, "Parameter space/module/locomotion");
  state(11, "chosen");
  drag(12, "Parameter space/plot", {0.7, 0.5}, {0.75, 0.5}, 120);
  state(70, "driving");
  state(131, "driven");
  state(200, "released");
  const EditorRun r = play();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.at.size(), 5u) << r.output;
  EXPECT_EQ(r.at.at("start")["plot_module"], "standing") << "the plot follows the figure";
  EXPECT_EQ(r.at.at("chosen")["plot_module"], "locomotion") << "the module combo";
  const json& driving = r.at.at("driving");
  ASSERT_TRUE(driving.contains("plot_drive")) << "pressing in the plot drives the figure";
  EXPECT_EQ(driving["plot_drive"]["module"], "locomotion");
  const double speed = driving["plot_drive"]["parameters"]["speed"];
  EXPECT_GT(speed, 2) << "the fast end of the speed axis";
  EXPECT_EQ(driving["figure"]["module"], "locomotion");
  EXPECT_NEAR(driving["figure"]["parameters"]["speed"].get<double>(), speed, 0.5);
  const auto ground = [&](const std::string& report) {
    const json& g = r.at.at(report)["figure"]["ground_position"];
    return std::hypot(g[0].get<double>(), g[1].get<double>());
  };
  // About 2 s at speed, less the start from standing.
  EXPECT_GT(ground("driven") - ground("start"), 2.0) << "the figure ran";
  EXPECT_FALSE(r.at.at("released").contains("plot_drive")) << "released: the pen has it again";
  std::cout << "[ blend space ] speed " << speed << " m/s from the plot; travel "
            << ground("driven") - ground("start") << " m in 2 s\n";
}

TEST_F(EditorClicks, TheSplittersResizeThePanelsAndSmallWindowsFit) {
  // The gutter left of the viewport, dragged 50 px right (the left column
  // grows from 380 to 430 px; it could to 436 before the right one gives way).
  state(3, "start");
  drag(4, "Viewport/view", {-0.005, 0.5}, {-0.005 + 50.0 / 568, 0.5}, 10);
  state(18, "dragged");
  const EditorRun r = play();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto start = widget(r.at.at("start"), "Viewport/view");
  const auto dragged = widget(r.at.at("dragged"), "Viewport/view");
  ASSERT_NEAR(start[2] - start[0], 568, 1) << "the layout this test aims at";
  EXPECT_NEAR(dragged[0] - start[0], 50, 2) << "the viewport's left edge moved with the drag";
  EXPECT_NEAR(dragged[2], start[2], 1) << "its right edge stayed";
  // The left column's last button on the new-example line stays inside it
  // (left of the viewport), however wide the column is.
  EXPECT_LE(widget(r.at.at("start"), "Examples/Analyze")[2], start[0]);
  EXPECT_LE(widget(r.at.at("dragged"), "Examples/Analyze")[2], dragged[0]);
  // The smallest window the editor is made for: every control inside it.
  script_.clear();
  click(3, "Viewport/Clips");
  click(6, row("Examples/example walk_slow"));
  state(9, "small");
  const EditorRun small = play("1024x768");
  ASSERT_EQ(small.exit_code, 0) << small.output;
  const json& widgets = small.at.at("small")["widgets"];
  for (const std::string name :
       {"Viewport/Clips", "Viewport/follow", "Timeline/Add keyframe here", "Timeline/Auto-mark all",
        "Examples/Add from here", "Examples/Analyze", "Examples/last = here",
        "Examples/Delete example", "Parameter space/plot", "Parameter space/x", "Parameter space/y",
        "Clips/Import"}) {
    ASSERT_TRUE(widgets.contains(name)) << name;
    const auto w = widget(small.at.at("small"), name);
    EXPECT_GE(w[0], 0) << name;
    EXPECT_LE(w[2], 1024) << name;
    EXPECT_LE(w[3], 768) << name;
  }
}

TEST_F(EditorClicks, TheViewportNavigatesAsInBlender) {
  const json centre = {{"widget", "Viewport/view"}, {"at", {0.5, 0.5}}};
  click(3, "Viewport/Clips");
  state(6, "start");
  drag(7, "Viewport/view", {0.5, 0.5}, {0.6, 0.5}, 5, "middle");
  state(15, "orbited");
  at(16, {{"key_down", "shift"}});
  drag(17, "Viewport/view", {0.5, 0.5}, {0.5, 0.6}, 5, "middle");
  at(25, {{"key_up", "shift"}});
  state(26, "panned");
  at(27, {{"key_down", "ctrl"}});
  drag(28, "Viewport/view", {0.5, 0.5}, {0.5, 0.4}, 5, "middle");
  at(36, {{"key_up", "ctrl"}});
  state(37, "zoomed");
  at(38, {{"move", centre}});
  at(39, {{"wheel", 2}});
  state(41, "wheeled");
  at(42, {{"key", "kp_1"}});
  state(44, "front");
  at(45, {{"key", "kp_3"}});
  state(47, "side");
  at(48, {{"key", "kp_7"}});
  state(50, "top");
  at(51, {{"key", "home"}});
  state(53, "home");
  at(54, {{"wheel", 6}});
  at(56, {{"key", "f"}});
  state(58, "framed");
  const EditorRun r = play();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.at.size(), 10u) << r.output;
  const auto camera = [&](const std::string& report, const char* field) {
    return r.at.at(report)["camera"][field];
  };
  const double width =
      widget(r.at.at("start"), "Viewport/view")[2] - widget(r.at.at("start"), "Viewport/view")[0];
  // MMB: 10 % of the view's width to the right turns the view 0.01 rad a pixel.
  EXPECT_NEAR(camera("orbited", "yaw").get<double>() - camera("start", "yaw").get<double>(),
              -0.1 * width * 0.01, 0.02)
      << "MMB orbits";
  EXPECT_DOUBLE_EQ(camera("orbited", "distance"), camera("start", "distance"));
  EXPECT_GT(std::abs(camera("panned", "target")[1].get<double>() -
                     camera("orbited", "target")[1].get<double>()),
            0.1)
      << "Shift+MMB pans";
  EXPECT_DOUBLE_EQ(camera("panned", "yaw"), camera("orbited", "yaw")) << "panning is no orbit";
  EXPECT_LT(camera("zoomed", "distance").get<double>(),
            0.8 * camera("panned", "distance").get<double>())
      << "Ctrl+MMB up zooms in";
  EXPECT_NEAR(camera("wheeled", "distance").get<double>(),
              camera("zoomed", "distance").get<double>() * 0.85 * 0.85, 1e-3)
      << "two wheel notches";
  EXPECT_NEAR(camera("front", "yaw").get<double>(), 0, 1e-6) << "numpad 1: the front";
  EXPECT_NEAR(camera("front", "pitch").get<double>(), 0, 1e-6);
  EXPECT_NEAR(camera("side", "yaw").get<double>(), M_PI / 2, 1e-6) << "numpad 3: the right";
  EXPECT_NEAR(camera("top", "pitch").get<double>(), 1.5, 1e-6) << "numpad 7: the top";
  // Home frames the figure and the origin, F the figure: both show a standing
  // actor whole (1.5 m at least in the frame) without being far off.
  for (const char* report : {"home", "framed"}) {
    const double d = camera(report, "distance");
    EXPECT_GT(d, 1.5) << report;
    EXPECT_LT(d, 8) << report;
  }
  EXPECT_GT(camera("framed", "distance").get<double>(),
            1.5 * camera("wheeled", "distance").get<double>() * std::pow(0.85, 6))
      << "F undid the zoom";
}

}  // namespace
}  // namespace penmime
