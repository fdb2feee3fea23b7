#include "editor_app.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "elided_text.h"
#include "gl.h"
#include "input_player.h"
#include "panels.h"
#include "pen_input.h"
#include "penmime/pen_trace.h"
#include "penmime/pipeline/error_line.h"
#include "penmime/pipeline/file_write.h"
#include "screenshot.h"
#include "state_report.h"

namespace penmime::editor {
namespace {

// Layout in ~/.config/penmime/editor.ini (XDG), so that it follows the user, not the folder.
std::string layout_file() {
  namespace fs = std::filesystem;
  const char* xdg = std::getenv("XDG_CONFIG_HOME");
  const char* home = std::getenv("HOME");
  if (!xdg && !home) return "penmime-editor.ini";
  const fs::path dir = (xdg ? fs::path(xdg) : fs::path(home) / ".config") / "penmime";
  std::error_code ignored;
  fs::create_directories(dir, ignored);
  return (dir / "editor.ini").string();
}

GLFWwindow* create_window(const AppOptions& options) {
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  // A screenshot must have exactly the size asked for.
  glfwWindowHint(GLFW_RESIZABLE, options.screenshot ? GLFW_FALSE : GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, options.headless ? GLFW_FALSE : GLFW_TRUE);
  GLFWwindow* window =
      glfwCreateWindow(options.width, options.height, "penmime-editor", nullptr, nullptr);
  if (!window) return nullptr;
  glfwMakeContextCurrent(window);
  glfwSwapInterval(options.screenshot || options.headless ? 0 : 1);
  return window;
}

void open_set(EditorState& state, const std::string& path) {
  try {
    state.document = std::make_unique<Document>(path);
    state.example.clear();
    state.clip_id = 0;
    state.frame = 0;
    state.frame_figure = true;
    // Start where there is something to see: the first example, else the first clip.
    const SetContents& c = state.document->contents();
    if (!c.examples.empty())
      select_example(state, c.examples.front());
    else if (!c.clips.empty())
      state.clip_id = c.clips.front().id;
    state.status = "opened " + path;
    // A set that makes a package opens with its figure ready for the pen.
    state.preview.preview = PenPreview();
    set_preview(state, state.preview.preview.sync(*state.document));
  } catch (const std::exception& e) {
    state.status = e.what();
  }
}

void save(EditorState& state) {
  if (!state.document) return;
  try {
    state.document->save();
    state.status = "saved " + state.document->path();
  } catch (const SetChangedOnDisk& e) {
    // The other program's edit stays; this session's can go to a file of its own.
    state.status =
        std::string(e.what()) + "; use File > Save As... to keep this version, or reopen";
  } catch (const std::exception& e) {
    state.status = std::string("save failed: ") + e.what();
  }
}

// A step the set can no longer take back (its rows edited without the
// history) is refused in the status line, the set as it was.
void undo(EditorState& state) {
  if (!state.document || !state.document->can_undo()) return;
  const std::string name = state.document->undo_name();
  try {
    state.document->undo();
    state.status = "undid " + name;
  } catch (const std::exception& e) {
    state.status = "undo " + name + ": " + e.what();
  }
}

void redo(EditorState& state) {
  if (!state.document || !state.document->can_redo()) return;
  const std::string name = state.document->redo_name();
  try {
    state.document->redo();
    state.status = "redid " + name;
  } catch (const std::exception& e) {
    state.status = "redo " + name + ": " + e.what();
  }
}

void shortcuts(EditorState& state) {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return;  // Ctrl+Z in a text field edits the text
  if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_Z, false)) io.KeyShift ? redo(state) : undo(state);
  if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_S, false)) save(state);
  if (!io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_SPACE, false)) state.playing = !state.playing;
}

void main_menu(EditorState& state, GLFWwindow* window, bool& open_popup, bool& save_as_popup,
               bool& export_popup) {
  if (!ImGui::BeginMainMenuBar()) return;
  Document* doc = state.document.get();
  WidgetMap& names = state.widgets;
  const bool file_menu = ImGui::BeginMenu("File");
  name_item(names, "Menu/File");
  if (file_menu) {
    // Opening another set while this one has unsaved edits would lose them: save or undo first.
    if (ImGui::MenuItem("Open...", nullptr, false, !doc || !doc->dirty())) open_popup = true;
    name_item(names, "File/Open...");
    if (ImGui::MenuItem("Save", "Ctrl+S", false, doc && doc->dirty())) save(state);
    name_item(names, "File/Save");
    if (ImGui::MenuItem("Save As...", nullptr, false, doc != nullptr)) save_as_popup = true;
    name_item(names, "File/Save As...");
    if (ImGui::MenuItem("Export package...", nullptr, false, doc != nullptr)) export_popup = true;
    name_item(names, "File/Export package...");
    ImGui::Separator();
    if (ImGui::MenuItem("Quit")) glfwSetWindowShouldClose(window, GLFW_TRUE);
    name_item(names, "File/Quit");
    ImGui::EndMenu();
  }
  const bool edit_menu = ImGui::BeginMenu("Edit");
  name_item(names, "Menu/Edit");
  if (edit_menu) {
    const std::string undo_label = "Undo " + (doc ? doc->undo_name() : "");
    const std::string redo_label = "Redo " + (doc ? doc->redo_name() : "");
    if (ImGui::MenuItem(undo_label.c_str(), "Ctrl+Z", false, doc && doc->can_undo())) undo(state);
    name_item(names, "Edit/Undo");
    if (ImGui::MenuItem(redo_label.c_str(), "Ctrl+Shift+Z", false, doc && doc->can_redo()))
      redo(state);
    name_item(names, "Edit/Redo");
    ImGui::EndMenu();
  }
  if (doc) {
    // The file's name; its folder on hover.
    const std::string name = std::filesystem::path(doc->path()).filename().string();
    ImGui::TextDisabled("%s%s", name.c_str(), doc->dirty() ? " (unsaved)" : "");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", doc->path().c_str());
  }
  ImGui::Separator();
  text_elided(state.status);
  ImGui::EndMainMenuBar();
}

void open_dialog(EditorState& state, bool open_popup) {
  static constexpr std::string_view kSetExtensions[] = {".sqlite"};
  char* path = state.open_path;
  if (open_popup) ImGui::OpenPopup("Open set");
  ImGui::SetNextWindowSize(ImVec2(560, 420), ImGuiCond_FirstUseEver);
  if (!ImGui::BeginPopupModal("Open set")) return;
  const float footer = ImGui::GetFrameHeightWithSpacing() * 1.2f;
  const BrowserAction action =
      file_browser(state.open_browser, kSetExtensions, false,
                   ImGui::GetContentRegionAvail().y - footer, state.widgets, "Open");
  const std::vector<std::string> picked = chosen(state.open_browser);
  if (action != BrowserAction::none && !picked.empty())
    std::snprintf(path, sizeof state.open_path, "%s", picked.front().c_str());
  const bool twice = action == BrowserAction::chosen;
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x - 130);
  const bool entered =
      ImGui::InputTextWithHint("##path", "path/to/set.pmset.sqlite", path, sizeof state.open_path,
                               ImGuiInputTextFlags_EnterReturnsTrue);
  name_item(state.widgets, "Open/path");
  ImGui::SameLine();
  const bool open = ImGui::Button("Open");
  name_item(state.widgets, "Open/Open");
  if ((entered || twice || open) && path[0]) {
    open_set(state, path);
    ImGui::CloseCurrentPopup();
  }
  ImGui::SameLine();
  if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
  name_item(state.widgets, "Open/Cancel");
  ImGui::EndPopup();
}

// Closing the window with unsaved edits asks first; returns true when the app may quit.
bool confirm_quit(EditorState& state, GLFWwindow* window) {
  if (!glfwWindowShouldClose(window)) return false;
  if (!state.document || !state.document->dirty()) return true;
  glfwSetWindowShouldClose(window, GLFW_FALSE);
  ImGui::OpenPopup("Unsaved changes");
  return false;
}

bool unsaved_changes_dialog(EditorState& state) {
  bool quit = false;
  if (!ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize))
    return false;
  ImGui::Text("%s has unsaved edits.", state.document->path().c_str());
  if (ImGui::Button("Save and quit")) {
    save(state);
    quit = !state.document->dirty();
  }
  name_item(state.widgets, "Unsaved/Save and quit");
  ImGui::SameLine();
  if (ImGui::Button("Quit without saving")) quit = true;
  name_item(state.widgets, "Unsaved/Quit without saving");
  ImGui::SameLine();
  const bool cancel = ImGui::Button("Cancel");
  name_item(state.widgets, "Unsaved/Cancel");
  if (cancel || quit) ImGui::CloseCurrentPopup();
  ImGui::EndPopup();
  return quit;
}

void panels(EditorState& state, Renderer& renderer) {
  PanelLayout& layout = state.panel_layout;
  begin_workspace(layout);
  const PanelRects& r = layout.rects;
  layout.next = r.clips;
  clips_panel(state);
  layout.next = r.examples;
  examples_panel(state);
  layout.next = r.viewport;
  viewport_panel(state, renderer);
  layout.next = r.bottom;
  if (state.preview.active)
    pen_panel(state);
  else
    timeline_panel(state);
  layout.next = r.parameters;
  parameter_space_panel(state);
  end_workspace(layout);
}

// The default font is drawn at 1:1 on whole pixels, so nearest sampling shows
// the same glyphs as linear; on a software rasteriser it makes every ImGui
// pixel cheaper (one texel fetch, not four). Lines then take their
// antialiasing from geometry, not from the atlas, which nearest would alias.
void sample_font_atlas_nearest() {
  ImGui::GetStyle().AntiAliasedLinesUseTex = false;
  ImGui_ImplOpenGL3_CreateDeviceObjects();  // else made at the first frame
  glBindTexture(GL_TEXTURE_2D, GLuint(intptr_t(ImGui::GetIO().Fonts->TexID)));
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glBindTexture(GL_TEXTURE_2D, 0);
}

// "studio.pmset.sqlite - penmime-editor", "*" while unsaved.
void show_title(GLFWwindow* window, const EditorState& state) {
  std::string title = "penmime-editor";
  if (state.document)
    title = std::filesystem::path(state.document->path()).filename().string() +
            (state.document->dirty() ? "*" : "") + " - " + title;
  static std::string shown;  // the window's, set only when it changes
  if (title != shown) glfwSetWindowTitle(window, (shown = title).c_str());
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

// One error line: names and values from the input are quoted with their
// control characters escaped, as the CLI's are.
void print_error(const std::string& line) {
  std::fprintf(stderr, "%s\n", escaped_controls(line).c_str());
}

// An output never replaces one of the run's inputs (the set and its SQLite
// side files, the script, the trace): why the first that would, else "".
std::string replaced_input(const AppOptions& options, const std::optional<InputPlayer>& player) {
  std::vector<std::string> inputs, outputs;
  for (const auto* input : {&options.set_path, &options.input, &options.pen})
    if (*input) inputs.push_back(**input);
  if (options.screenshot) outputs.push_back(*options.screenshot);
  if (player)
    for (const InputEvent& e : player->script().events)
      if (e.kind == InputKind::screenshot || e.kind == InputKind::state) outputs.push_back(e.text);
  try {
    for (const std::string& output : outputs) check_output_path(output, inputs);
  } catch (const FileWriteError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

int run_editor(const AppOptions& options) {
  // A bad trace is bad input: refused before any window opens.
  PenTraceResult trace;
  if (options.pen && !(trace = read_pen_trace(*options.pen))) {
    print_error(trace.error);
    return 2;
  }
  std::optional<InputPlayer> player;
  if (options.input) {
    InputScript script = read_input_script(*options.input);
    if (!script) {
      print_error(script.error);
      return 2;
    }
    if (!options.headless) {
      std::fprintf(stderr, "penmime-editor: --input plays only with --headless\n");
      return 2;
    }
    player.emplace(std::move(script));
  }
  if (const std::string refused = replaced_input(options, player); !refused.empty()) {
    print_error("penmime-editor: " + refused);
    return 2;
  }
  // Screenshots and headless runs take a fixed step and stop after `frames`.
  const bool fixed_step = options.screenshot || options.headless;
  const int frames = player ? std::max(options.frames, player->last_frame() + 1) : options.frames;
  // The set opens before the window, so that a bad one is refused without
  // a display.
  EditorState state;
  if (options.set_path) open_set(state, *options.set_path);
  if (fixed_step && !state.document) {
    print_error("penmime-editor: " + state.status);
    return 2;  // a set it cannot open is bad input
  }
  if (options.pen && state.document && !state.preview.active) {
    print_error("penmime-editor: " + *options.set_path +
                ": no figure to drive: " + state.preview.preview.error());
    return 2;
  }
  if (!glfwInit()) {
    std::fprintf(stderr, "penmime-editor: no display (GLFW could not start)\n");
    return 1;
  }
  GLFWwindow* window = create_window(options);
  if (!window) {
    std::fprintf(stderr, "penmime-editor: no OpenGL 3.3 core context\n");
    glfwTerminate();
    return 1;
  }
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  const std::string ini = layout_file();
  // Screenshots use the default layout, never the user's.
  ImGui::GetIO().IniFilename = fixed_step ? nullptr : ini.c_str();
  ImGui::StyleColorsDark();
  ImGui::GetStyle().WindowRounding = 3;
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  sample_font_atlas_nearest();

  int exit_code = 0;
  {
    Renderer renderer;
    register_layout_settings(state.panel_layout);  // before the first frame reads the ini file
    // Without a trace a screenshot plays the first example, as before the preview.
    if (options.pen) {
      state.preview.preview.set_performance(std::move(trace.samples));
      replay_from(state, 0);
    } else if (options.screenshot) {
      set_preview(state, false);
      state.playing = true;
    }
    state.widgets.recording = player.has_value();
    std::vector<double> frame_ms;
    auto last = std::chrono::steady_clock::now();
    for (int frame = 0; exit_code == 0; ++frame) {
      const auto start = std::chrono::steady_clock::now();
      glfwPollEvents();
      // A screenshot advances by a fixed step, so the same N gives the same picture.
      const double dt = fixed_step ? 1.0 / 60 : std::chrono::duration<double>(start - last).count();
      last = start;
      if (!state.import_job) advance_playback(state, dt);
      // The pen clock is the steady clock the tablet stream stamps samples
      // with; a fixed step keeps its own, so that a script's drag has the
      // speed it was written with.
      const double now =
          fixed_step ? frame * dt : std::chrono::duration<double>(start.time_since_epoch()).count();
      if (!state.import_job && state.preview.active) advance_preview(state, dt, now);
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      if (player) {
        const std::string missed = player->play(frame, window, state.widgets);
        if (!missed.empty()) {
          print_error(missed);
          exit_code = 2;
          break;
        }
      }
      start_widget_frame(state.widgets);
      ImGui::NewFrame();
      show_title(window, state);
      bool open_popup = false, save_as_popup = false, export_popup = false, quit = false;
      if (state.import_job) {
        import_progress(state);  // until it ends, the Document is the import's
      } else {
        shortcuts(state);
        main_menu(state, window, open_popup, save_as_popup, export_popup);
        panels(state, renderer);
        apply_requested_edits(state);
        open_dialog(state, open_popup);
        save_as_dialog(state, save_as_popup);
        export_dialog(state, export_popup);
        const bool asked = confirm_quit(state, window);
        quit = unsaved_changes_dialog(state) || asked;
      }
      ImGui::Render();
      int width = 0, height = 0;
      glfwGetFramebufferSize(window, &width, &height);
      glViewport(0, 0, width, height);
      const ImVec4 clear = panel_clear_color();
      glClearColor(clear.x, clear.y, clear.z, clear.w);
      glClear(GL_COLOR_BUFFER_BIT);
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      const bool last_frame = fixed_step && frame + 1 >= frames;
      // Reading back and encoding screenshots is no part of drawing a frame:
      // its time is left out of the frame's.
      const auto shot = std::chrono::steady_clock::now();
      if (last_frame && options.screenshot &&
          !write_screenshot(*options.screenshot, width, height)) {
        print_error("penmime-editor: cannot write " + *options.screenshot);
        exit_code = 1;
      }
      if (player)
        for (const InputEvent* e : player->captures(frame)) {
          const bool written = e->kind == InputKind::screenshot
                                   ? write_screenshot(e->text, width, height)
                                   : write_state_report(e->text, state, frame);
          if (!written) {
            print_error("penmime-editor: cannot write " + e->text);
            exit_code = 1;
          }
        }
      const auto screenshot_time = std::chrono::steady_clock::now() - shot;
      glfwSwapBuffers(window);
      frame_ms.push_back(std::chrono::duration<double, std::milli>(
                             std::chrono::steady_clock::now() - start - screenshot_time)
                             .count());
      if (last_frame || quit) break;
    }
    // The first frame compiles the shaders (a software renderer's are JIT
    // code): the largest after it is the steadier figure.
    if (fixed_step && exit_code == 0 && !frame_ms.empty())
      std::printf(
          "{\"frames\":%zu,\"frame_ms_median\":%.2f,\"frame_ms_max\":%.2f,\"first_frame_ms\":%.2f,"
          "\"frame_ms_max_after_first\":%.2f,\"viewport_triangles\":%ld,\"viewport_draw_calls\":%d}"
          "\n",
          frame_ms.size(), median(frame_ms), *std::max_element(frame_ms.begin(), frame_ms.end()),
          frame_ms.front(),
          frame_ms.size() > 1 ? *std::max_element(frame_ms.begin() + 1, frame_ms.end()) : 0.0,
          renderer.stats().triangles, renderer.stats().draw_calls);
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return exit_code;
}

}  // namespace penmime::editor
