#pragma once
// The JSON a user's file holds (recipes, joint maps), parsed with the one
// message a reader gives: "path:line: reason", without nlohmann's tags.

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace penmime {

// Throws ImportError("path:line: reason") for text that is not JSON.
nlohmann::json parse_json_input(std::string_view text, const std::string& path);

}  // namespace penmime
