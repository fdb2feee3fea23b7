// Clips: what the set holds (fps, duration, contacts at a glance) and import.

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "panels.h"

namespace penmime::editor {
namespace {

// One thin bar per foot across the clip: where the foot is planted.
void contacts_strip(const std::vector<FootContact>& contacts, int frame_count, ImVec2 size) {
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  draw->AddRectFilled(origin, ImVec2(origin.x + size.x, origin.y + size.y),
                      IM_COL32(40, 40, 45, 255));
  const float row = size.y / 2, per_frame = size.x / std::max(frame_count, 1);
  for (const FootContact& c : contacts) {
    const float y = origin.y + (c.foot == Foot::left ? 0 : row);
    draw->AddRectFilled(
        ImVec2(origin.x + c.first_frame * per_frame, y + 1),
        ImVec2(origin.x + (c.last_frame + 1) * per_frame, y + row - 1),
        c.foot == Foot::left ? IM_COL32(90, 170, 255, 255) : IM_COL32(255, 150, 60, 255));
  }
  ImGui::Dummy(size);
}

constexpr std::string_view kClipExtensions[] = {".bvh", ".gltf", ".glb"};

// The files to import: one file, or every clip file in a folder.
std::vector<std::string> files_at(const std::string& path) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(path)) return {path};
  std::vector<std::string> out;
  for (const DirectoryEntry& e : list_directory(path, kClipExtensions))
    if (!e.is_directory) out.push_back((fs::path(path) / e.name).string());
  return out;
}

// The module the imported clips become examples of, and whether only their middle cycle.
// `window` names the controls: "Clips" in the panel, "Import clips" in the dialog.
void module_choice(WidgetMap& names, ImportForm& form, const std::string& window) {
  std::string modules = std::string("clips only") + '\0';
  for (int k = 0; k < kModuleKindCount; ++k)
    modules += std::string(module_name(static_cast<ModuleKind>(k))) + '\0';
  ImGui::SetNextItemWidth(140);
  combo(names, window + "/module", "##module", &form.module, modules.c_str());
  ImGui::SameLine();
  ImGui::BeginDisabled(form.module == 0);
  ImGui::Checkbox("one cycle", &form.one_cycle);
  name_item(names, window + "/one cycle");
  ImGui::EndDisabled();
}

// Many files take seconds: the import runs as a job the window shows the progress of.
void start_import(EditorState& state, std::vector<std::string> files) {
  const ImportForm& form = state.import_form;
  AddRequest request;
  request.files = std::move(files);
  if (form.module > 0) request.module = static_cast<ModuleKind>(form.module - 1);
  if (form.module > 0 && form.one_cycle) request.cycles = CycleSplit::middle_cycle;
  state.import_job = std::make_unique<ImportJob>(*state.document, std::move(request));
}

void browse_dialog(EditorState& state) {
  ImportForm& form = state.import_form;
  ImGui::SetNextWindowSize(ImVec2(560, 420), ImGuiCond_FirstUseEver);
  if (!ImGui::BeginPopupModal("Import clips")) return;
  const float footer = ImGui::GetFrameHeightWithSpacing() * 2.2f;
  const bool twice =
      file_browser(form.browser, kClipExtensions, true, ImGui::GetContentRegionAvail().y - footer,
                   state.widgets, "Import clips") == BrowserAction::chosen;
  const std::vector<std::string> files = chosen(form.browser);
  ImGui::Text("%zu file%s selected (Ctrl+click adds, Shift+click extends)", files.size(),
              files.size() == 1 ? "" : "s");
  module_choice(state.widgets, form, "Import clips");
  ImGui::SameLine();
  ImGui::BeginDisabled(files.empty());
  const bool import = ImGui::Button("Import");
  name_item(state.widgets, "Import clips/Import");
  if (import || (twice && !files.empty())) {
    start_import(state, files);
    ImGui::CloseCurrentPopup();
  }
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
  name_item(state.widgets, "Import clips/Cancel");
  ImGui::EndPopup();
}

void import_form(EditorState& state) {
  ImportForm& form = state.import_form;
  if (ImGui::Button("Browse...")) ImGui::OpenPopup("Import clips");
  name_item(state.widgets, "Clips/Browse...");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(-1);
  ImGui::InputTextWithHint("##path", "or type a file or folder (.bvh .gltf .glb)", form.path,
                           sizeof form.path);
  name_item(state.widgets, "Clips/path");
  module_choice(state.widgets, form, "Clips");
  ImGui::SameLine();
  if (ImGui::Button("Import") && form.path[0]) {
    try {
      start_import(state, files_at(form.path));
    } catch (const std::exception& e) {
      state.status = e.what();
    }
  }
  name_item(state.widgets, "Clips/Import");
  browse_dialog(state);
}

}  // namespace

void import_progress(EditorState& state) {
  ImportJob& job = *state.import_job;
  if (job.finished()) {
    state.status = job.error().empty() ? "done: " + job.name() : job.name() + ": " + job.error();
    state.import_job.reset();
    return;
  }
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(display.x / 2, display.y / 2), ImGuiCond_Always,
                          ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSize(ImVec2(480, 0));
  ImGui::Begin("Importing", nullptr, ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoResize);
  const size_t total = std::max<size_t>(job.total(), 1);
  char overlay[64];
  std::snprintf(overlay, sizeof overlay, "%zu of %zu files", job.done(), job.total());
  ImGui::ProgressBar(static_cast<float>(job.done()) / total, ImVec2(-1, 0), overlay);
  ImGui::TextDisabled("%s", std::filesystem::path(job.current_file()).filename().string().c_str());
  ImGui::End();
}

void clips_panel(EditorState& state) {
  begin_panel(state.panel_layout, "Clips");
  if (!state.document) {
    ImGui::TextDisabled("No set open (File > Open).");
    end_panel();
    return;
  }
  Document& doc = *state.document;
  const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV |
                                ImGuiTableFlags_ScrollY | ImGuiTableFlags_Resizable;
  const float table_height =
      ImGui::GetContentRegionAvail().y - ImGui::GetFrameHeightWithSpacing() * 2.4f;
  if (ImGui::BeginTable("clips", 4, flags, ImVec2(0, std::max(table_height, 60.0f)))) {
    ImGui::TableSetupScrollFreeze(0, 1);
    ImGui::TableSetupColumn("clip", ImGuiTableColumnFlags_WidthStretch, 2);
    ImGui::TableSetupColumn("fps", ImGuiTableColumnFlags_WidthFixed, 30);
    ImGui::TableSetupColumn("s", ImGuiTableColumnFlags_WidthFixed, 36);
    ImGui::TableSetupColumn("contacts L/R", ImGuiTableColumnFlags_WidthStretch, 1);
    ImGui::TableHeadersRow();
    for (const ClipRecord& c : doc.contents().clips) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::PushID(static_cast<int>(c.id));
      if (ImGui::Selectable(c.name.c_str(), state.clip_id == c.id,
                            ImGuiSelectableFlags_SpanAllColumns)) {
        state.clip_id = c.id;
        state.example.clear();
        state.frame = 0;
        state.frame_figure = true;
      }
      name_item(state.widgets, "Clips/clip " + c.name);
      if (ImGui::IsItemHovered())  // the column may cut the name
        ImGui::SetTooltip("%s\n%s", c.name.c_str(), c.source_path.c_str());
      ImGui::TableNextColumn();
      ImGui::Text("%.0f", 1.0 / c.frame_time);
      ImGui::TableNextColumn();
      ImGui::Text("%.1f", (c.frame_count - 1) * c.frame_time);
      ImGui::TableNextColumn();
      const auto contacts = doc.contents().contacts.find(c.id);
      if (contacts != doc.contents().contacts.end())
        contacts_strip(contacts->second, c.frame_count,
                       ImVec2(ImGui::GetContentRegionAvail().x, ImGui::GetTextLineHeight()));
      ImGui::PopID();
    }
    ImGui::EndTable();
  }
  import_form(state);
  end_panel();
}

}  // namespace penmime::editor
