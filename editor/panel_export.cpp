// Export: the runtime package of the set as it is in the editor (saved or
// not), with the validation report first; a set with problems cannot export.

#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>

#include "panels.h"
#include "penmime/pipeline/package_writer.h"
#include "penmime/pipeline/set_assembly.h"

namespace penmime::editor {
namespace {

// Beside the set, named after it: studio.pmset.sqlite -> studio.pmpkg.
std::string default_package_path(const std::string& set_path) {
  std::string stem = std::filesystem::path(set_path).filename().string();
  for (const char* suffix : {".sqlite", ".pmset"})
    if (stem.ends_with(suffix)) stem.resize(stem.size() - std::strlen(suffix));
  return (std::filesystem::path(set_path).parent_path() / (stem + ".pmpkg")).string();
}

// Per module: how many examples and how well each is predicted by the others.
void module_summary(const Validation& validation) {
  for (const ModuleCheck& m : validation.modules) {
    double sum = 0;
    int counted = 0;
    for (const auto& [name, error] : m.leave_one_out)
      if (std::isfinite(error)) sum += error, ++counted;
    if (counted)
      ImGui::Text("%-14s %2zu examples, leave-one-out %.1f cm",
                  std::string(module_name(m.module)).c_str(), m.leave_one_out.size(),
                  100 * sum / counted);
    else
      ImGui::Text("%-14s %2zu examples", std::string(module_name(m.module)).c_str(),
                  m.leave_one_out.size());
  }
}

void export_package(EditorState& state) {
  try {
    const MotionSet set =
        assemble_motion_set(state.document->set(), static_cast<int64_t>(std::time(nullptr)));
    save_package(set, state.export_path);
    state.export_error.clear();
    state.status = "exported " + std::string(state.export_path) + " (" +
                   std::to_string(std::filesystem::file_size(state.export_path)) + " bytes)";
    ImGui::CloseCurrentPopup();
  } catch (const std::exception& e) {
    state.export_error = e.what();
  }
}

}  // namespace

void export_dialog(EditorState& state, bool open) {
  if (open) {
    std::snprintf(state.export_path, sizeof state.export_path, "%s",
                  default_package_path(state.document->path()).c_str());
    state.export_error.clear();
    ImGui::OpenPopup("Export package");
  }
  ImGui::SetNextWindowSize(ImVec2(560, 380), ImGuiCond_FirstUseEver);
  if (!ImGui::BeginPopupModal("Export package")) return;
  const Validation& validation = state.document->validation();
  const float footer = ImGui::GetFrameHeightWithSpacing() * 2.5f;
  ImGui::BeginChild("report", ImVec2(0, ImGui::GetContentRegionAvail().y - footer), true);
  module_summary(validation);
  ImGui::Separator();
  validation_messages(state, validation);
  ImGui::EndChild();
  if (!state.export_error.empty())
    ImGui::TextColored(ImVec4(1, 0.5f, 0.4f, 1), "%s", state.export_error.c_str());
  else
    ImGui::TextDisabled("Exports the set as it is now, unsaved edits included.");
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x - 140);
  ImGui::InputText("##path", state.export_path, sizeof state.export_path);
  name_item(state.widgets, "Export/path");
  ImGui::SameLine();
  ImGui::BeginDisabled(!validation.ok() || !state.export_path[0]);
  if (ImGui::Button("Export")) export_package(state);
  name_item(state.widgets, "Export/Export");
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
  name_item(state.widgets, "Export/Cancel");
  ImGui::EndPopup();
}

}  // namespace penmime::editor
