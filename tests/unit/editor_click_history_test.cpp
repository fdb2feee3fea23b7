// Undo and redo are the set's history (DESIGN §4): clicked in the editor,
// an undo takes back an edit a closed session saved, and one `penmime set`
// made; the result is read back from the set on disk.

#include <chrono>
#include <thread>

#include "editor_clicks.h"
#include "penmime/pipeline/motion_set_db.h"
#include "test_support.h"

namespace penmime {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// The value and source of an example's parameter in the set on disk.
ParameterRecord saved_parameter(const std::string& set_path, const std::string& example,
                                Parameter parameter) {
  MotionSetDb set = MotionSetDb::open(set_path, false);
  for (const ParameterRecord& p : set.parameters(set.find_example(example)->id))
    if (p.name == parameter) return p;
  throw std::runtime_error("no such parameter");
}

TEST_F(EditorClicks, AnUndoOutlivesTheEditorThatMadeTheEdit) {
  const ParameterRecord original = saved_parameter(set_, "walk_slow", Parameter::speed);
  click(3, "Viewport/Clips");
  click(5, row("Examples/example walk_slow"));
  type_into(8, "Examples/parameter speed", "0.65");
  at(16, {{"key", "ctrl+s"}});
  state(19, "saved");
  click(21, "Menu/File");
  click(25, "File/Quit");  // saved: it quits without asking
  const EditorRun first = play();
  ASSERT_EQ(first.exit_code, 0) << first.output;
  ASSERT_EQ(first.at.size(), 1u) << first.output;
  EXPECT_FALSE(first.at.at("saved")["document"]["dirty"].get<bool>());
  EXPECT_DOUBLE_EQ(saved_parameter(set_, "walk_slow", Parameter::speed).value, 0.65);

  // The next session: the edit is the one to undo, from the Edit menu.
  script_.clear();
  state(3, "opened");
  click(5, "Viewport/Clips");
  click(7, row("Examples/example walk_slow"));
  click(10, "Menu/Edit");
  click(14, "Edit/Undo");
  state(17, "undone");
  at(19, {{"key", "ctrl+s"}});
  state(22, "saved");
  const EditorRun second = play();
  ASSERT_EQ(second.exit_code, 0) << second.output;
  ASSERT_EQ(second.at.size(), 3u) << second.output;
  const json& opened = second.at.at("opened")["document"];
  EXPECT_TRUE(opened["can_undo"].get<bool>());
  EXPECT_EQ(opened["undo"], "speed of walk_slow");
  EXPECT_FALSE(opened["dirty"].get<bool>());
  const json& undone = second.at.at("undone");
  EXPECT_EQ(undone["status"], "undid speed of walk_slow");
  EXPECT_DOUBLE_EQ(undone["document"]["parameters"]["speed"]["value"].get<double>(),
                   original.value);
  EXPECT_EQ(undone["document"]["parameters"]["speed"]["manual"].get<bool>(), original.manual);
  EXPECT_TRUE(undone["document"]["dirty"].get<bool>());
  EXPECT_EQ(undone["document"]["redo"], "speed of walk_slow");
  const ParameterRecord restored = saved_parameter(set_, "walk_slow", Parameter::speed);
  EXPECT_DOUBLE_EQ(restored.value, original.value) << "the undo saved";
  EXPECT_EQ(restored.manual, original.manual);
}

TEST_F(EditorClicks, TheEditorUndoesAPenmimeSetEdit) {
  const ParameterRecord original = saved_parameter(set_, "walk", Parameter::duck);
  const test::CommandResult edit = test::run_penmime("set param '" + set_ + "' walk duck 0.07");
  ASSERT_EQ(edit.exit_code, 0) << edit.err;
  state(3, "opened");
  click(5, "Viewport/Clips");
  click(7, row("Examples/example walk"));
  state(10, "edited");
  at(12, {{"key", "ctrl+z"}});
  state(15, "undone");
  at(17, {{"key", "ctrl+shift+z"}});
  state(20, "redone");
  at(22, {{"key", "ctrl+z"}});
  at(25, {{"key", "ctrl+s"}});
  state(28, "saved");
  const EditorRun r = play();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.at.size(), 5u) << r.output;
  EXPECT_EQ(r.at.at("opened")["document"]["undo"], "duck of walk") << "penmime set's step";
  const auto duck = [&](const std::string& report) {
    return r.at.at(report)["document"]["parameters"]["duck"];
  };
  EXPECT_DOUBLE_EQ(duck("edited")["value"].get<double>(), 0.07);
  EXPECT_DOUBLE_EQ(duck("undone")["value"].get<double>(), original.value);
  EXPECT_EQ(duck("undone")["manual"].get<bool>(), original.manual);
  EXPECT_DOUBLE_EQ(duck("redone")["value"].get<double>(), 0.07);
  EXPECT_FALSE(r.at.at("saved")["document"]["dirty"].get<bool>());
  const ParameterRecord saved = saved_parameter(set_, "walk", Parameter::duck);
  EXPECT_DOUBLE_EQ(saved.value, original.value);
  EXPECT_EQ(saved.manual, original.manual);
}

// `penmime set param` on the set while the editor has it open, between two
// frames (the script waits for the test's edit): Save refuses, the status
// line says why, the edit stays on disk, and Save As keeps the session's.
TEST_F(EditorClicks, SaveRefusesASetAnotherProgramEditedAndSaysWhy) {
  const ParameterRecord speed = saved_parameter(set_, "walk_slow", Parameter::speed);
  const std::string mine = (dir_ / "mine.pmset.sqlite").string();
  click(3, "Viewport/Clips");
  click(5, row("Examples/example walk_slow"));
  type_into(8, "Examples/parameter speed", "0.65");
  state(14, "edited");
  at(15, {{"wait", "edited-on-disk"}});
  at(17, {{"key", "ctrl+s"}});
  state(20, "refused");
  click(22, "Menu/File");
  click(26, "File/Save As...");
  type_into(30, "Save as/path", mine);
  state(38, "kept");
  test::CommandResult outside;
  std::thread other_program([&] {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!fs::exists(dir_ / "edited.json") && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    outside = test::run_penmime("set param '" + set_ + "' walk duck 0.07");
    std::ofstream(dir_ / "edited-on-disk") << "go\n";
  });
  const EditorRun r = play();
  other_program.join();
  ASSERT_EQ(outside.exit_code, 0) << outside.err;
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.at.size(), 3u) << r.output;
  const json& refused = r.at.at("refused");
  EXPECT_EQ(refused["status"],
            set_ +
                " changed on disk since it was opened or last saved (another program edited "
                "it): not saved; use File > Save As... to keep this version, or reopen");
  EXPECT_TRUE(refused["document"]["dirty"].get<bool>());
  const ParameterRecord duck = saved_parameter(set_, "walk", Parameter::duck);
  EXPECT_DOUBLE_EQ(duck.value, 0.07) << "the save overwrote the other program's edit";
  EXPECT_DOUBLE_EQ(saved_parameter(set_, "walk_slow", Parameter::speed).value, speed.value);
  EXPECT_EQ(r.at.at("kept")["status"], "saved as " + mine);
  EXPECT_DOUBLE_EQ(saved_parameter(mine, "walk_slow", Parameter::speed).value, 0.65);
}

// File > Save As: the session goes to a new file, the one it came from is
// left as it was (the way to keep edits when Save refuses to overwrite
// another program's), and the next Save writes the new file.
TEST_F(EditorClicks, SaveAsWritesANewFileTheNextSaveGoesTo) {
  const ParameterRecord original = saved_parameter(set_, "walk_slow", Parameter::speed);
  const std::string mine = (dir_ / "mine.pmset.sqlite").string();
  click(3, "Viewport/Clips");
  click(5, row("Examples/example walk_slow"));
  type_into(8, "Examples/parameter speed", "0.65");
  click(16, "Menu/File");
  click(20, "File/Save As...");
  state(23, "dialog");
  type_into(25, "Save as/path", mine);  // Enter saves
  state(33, "saved");
  type_into(35, "Examples/parameter speed", "0.7");
  at(43, {{"key", "ctrl+s"}});
  state(46, "resaved");
  const EditorRun r = play();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.at.size(), 3u) << r.output;
  EXPECT_EQ(r.at.at("dialog")["document"]["path"], set_);
  EXPECT_TRUE(r.at.at("dialog")["widgets"].contains("Save as/path"));
  const json& saved = r.at.at("saved");
  EXPECT_EQ(saved["status"], "saved as " + mine);
  EXPECT_EQ(saved["document"]["path"], mine);
  EXPECT_FALSE(saved["document"]["dirty"].get<bool>());
  EXPECT_FALSE(saved["widgets"].contains("Save as/path")) << "the dialog closes";
  EXPECT_EQ(r.at.at("resaved")["status"], "saved " + mine);
  EXPECT_DOUBLE_EQ(saved_parameter(mine, "walk_slow", Parameter::speed).value, 0.7);
  const ParameterRecord left = saved_parameter(set_, "walk_slow", Parameter::speed);
  EXPECT_DOUBLE_EQ(left.value, original.value) << "Save As wrote to the set it came from";
  EXPECT_EQ(left.manual, original.manual);
}

}  // namespace
}  // namespace penmime
