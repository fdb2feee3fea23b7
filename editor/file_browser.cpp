#include "file_browser.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>

namespace penmime::editor {
namespace {

void enter(FileBrowser& browser, const std::filesystem::path& directory) {
  browser.directory = directory;
  browser.listed = false;
  browser.selected.clear();
  browser.last_clicked = -1;
}

// The path as one button per folder, so any parent is one click away.
void breadcrumbs(FileBrowser& browser) {
  std::filesystem::path so_far;
  int i = 0;
  for (const std::filesystem::path& part : browser.directory) {
    so_far /= part;
    if (i > 0) ImGui::SameLine(0, 2);
    ImGui::PushID(i++);
    if (ImGui::SmallButton(part.string().c_str())) {
      ImGui::PopID();
      enter(browser, so_far);
      return;
    }
    ImGui::PopID();
  }
}

std::string size_text(uintmax_t bytes) {
  char text[32];
  if (bytes >= 1 << 20)
    std::snprintf(text, sizeof text, "%.1f MB", bytes / 1048576.0);
  else
    std::snprintf(text, sizeof text, "%.0f kB", std::max(1.0, bytes / 1024.0));
  return text;
}

void click_file(FileBrowser& browser, int row, bool multiple) {
  const ImGuiIO& io = ImGui::GetIO();
  const std::string& name = browser.entries[row].name;
  if (multiple && io.KeyShift && browser.last_clicked >= 0) {
    const int a = std::min(row, browser.last_clicked), b = std::max(row, browser.last_clicked);
    for (int r = a; r <= b; ++r)
      if (!browser.entries[r].is_directory) browser.selected.insert(browser.entries[r].name);
    return;
  }
  if (multiple && io.KeyCtrl) {
    if (!browser.selected.erase(name)) browser.selected.insert(name);
  } else {
    browser.selected = {name};
  }
  browser.last_clicked = row;
}

}  // namespace

BrowserAction file_browser(FileBrowser& browser, std::span<const std::string_view> extensions,
                           bool multiple, float height, WidgetMap& names, std::string_view window) {
  const std::string prefix(window);
  if (!browser.listed) {
    browser.listed = true;
    browser.error.clear();
    try {
      browser.entries = list_directory(browser.directory, extensions);
    } catch (const std::exception& e) {
      browser.entries.clear();
      browser.error = e.what();
    }
  }
  if (ImGui::SmallButton("Up")) enter(browser, browser.directory.parent_path());
  name_item(names, prefix + "/Up");
  ImGui::SameLine();
  breadcrumbs(browser);
  BrowserAction action = BrowserAction::none;
  ImGui::BeginChild("entries", ImVec2(0, height), true);
  if (!browser.error.empty())
    ImGui::TextColored(ImVec4(1, 0.5f, 0.4f, 1), "%s", browser.error.c_str());
  std::filesystem::path go_to;
  for (int row = 0; row < static_cast<int>(browser.entries.size()); ++row) {
    const DirectoryEntry& e = browser.entries[row];
    ImGui::PushID(row);
    const std::string label = e.is_directory ? e.name + "/" : e.name;
    const bool selected = !e.is_directory && browser.selected.count(e.name);
    if (ImGui::Selectable(label.c_str(), selected, ImGuiSelectableFlags_AllowDoubleClick)) {
      const bool twice = ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left);
      if (e.is_directory && twice) go_to = browser.directory / e.name;
      if (!e.is_directory) {
        click_file(browser, row, multiple);
        action = twice ? BrowserAction::chosen : BrowserAction::selected;
      }
    }
    name_item(names, prefix + "/entry " + label);
    if (!e.is_directory) {
      ImGui::SameLine(ImGui::GetWindowContentRegionMax().x - 70);
      ImGui::TextDisabled("%s", size_text(e.size).c_str());
    }
    ImGui::PopID();
  }
  if (browser.entries.empty() && browser.error.empty())
    ImGui::TextDisabled("(nothing to open here)");
  ImGui::EndChild();
  if (!go_to.empty()) enter(browser, go_to);
  return action;
}

std::vector<std::string> chosen(const FileBrowser& browser) {
  std::vector<std::string> out;
  for (const std::string& name : browser.selected)
    out.push_back((browser.directory / name).string());
  return out;
}

}  // namespace penmime::editor
