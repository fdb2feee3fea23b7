// Save As: the set as it is in the editor, to a new file, which the editor
// then edits; the way to keep this session's edits when another program
// changed the set on disk and Save refuses to overwrite its edit.

#include <cstdio>

#include "panels.h"

namespace penmime::editor {
namespace {

void save_as(EditorState& state) {
  try {
    state.document->save_as(state.save_as_path);
    state.save_as_error.clear();
    state.status = "saved as " + state.document->path();
    ImGui::CloseCurrentPopup();
  } catch (const std::exception& e) {
    state.save_as_error = e.what();
  }
}

}  // namespace

void save_as_dialog(EditorState& state, bool open) {
  if (open) {
    std::snprintf(state.save_as_path, sizeof state.save_as_path, "%s",
                  state.document->path().c_str());
    state.save_as_error.clear();
    ImGui::OpenPopup("Save set as");
  }
  if (!ImGui::BeginPopupModal("Save set as", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
  if (!state.save_as_error.empty())
    ImGui::TextColored(ImVec4(1, 0.5f, 0.4f, 1), "%s", state.save_as_error.c_str());
  else
    ImGui::TextDisabled("A new file: an existing one is never replaced.");
  ImGui::SetNextItemWidth(420);
  const bool entered =
      ImGui::InputTextWithHint("##path", "path/to/new.pmset.sqlite", state.save_as_path,
                               sizeof state.save_as_path, ImGuiInputTextFlags_EnterReturnsTrue);
  name_item(state.widgets, "Save as/path");
  ImGui::SameLine();
  const bool save = ImGui::Button("Save");
  name_item(state.widgets, "Save as/Save");
  if ((entered || save) && state.save_as_path[0]) save_as(state);
  ImGui::SameLine();
  if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
  name_item(state.widgets, "Save as/Cancel");
  ImGui::EndPopup();
}

}  // namespace penmime::editor
