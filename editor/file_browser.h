#pragma once
// A file browser drawn inside the current ImGui window: the folder's path as
// buttons (click one to go up), its folders and the files that can be opened;
// click selects, Ctrl+click adds, Shift+click extends, double-click enters a
// folder or chooses a file.

#include <filesystem>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "directory_listing.h"
#include "widget_map.h"

namespace penmime::editor {

struct FileBrowser {
  std::filesystem::path directory = std::filesystem::current_path();
  std::vector<DirectoryEntry> entries;
  bool listed = false;             // `entries` are those of `directory`
  std::string error;               // why `directory` could not be listed
  std::set<std::string> selected;  // file names in `directory`
  int last_clicked = -1;           // row a Shift+click extends from
};

enum class BrowserAction { none, selected, chosen };  // chosen: a file was double-clicked

// Draws the browser in a child region of `height` pixels and says what the
// user did this frame; `chosen()` gives what is selected now. Its rows are
// named "<window>/entry <name>" in `names`, the Up button "<window>/Up".
BrowserAction file_browser(FileBrowser& browser, std::span<const std::string_view> extensions,
                           bool multiple, float height, WidgetMap& names, std::string_view window);
// Full paths of the selected files, in name order.
std::vector<std::string> chosen(const FileBrowser& browser);

}  // namespace penmime::editor
