#include "penmime/pipeline/json_input.h"

#include <algorithm>

#include "penmime/pipeline/import_error.h"

namespace penmime {
namespace {

// "path:line: reason" from nlohmann's parse error, whose byte offset locates it.
[[noreturn]] void throw_syntax_error(const std::string& path, std::string_view text,
                                     const nlohmann::json::parse_error& e) {
  const size_t end = std::min<size_t>(e.byte, text.size());
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + end, '\n'));
  std::string reason = e.what();
  const size_t colon = reason.find(": ", reason.find("parse error"));
  if (colon != std::string::npos) reason = reason.substr(colon + 2);
  throw_import_error(path, line, reason);
}

}  // namespace

nlohmann::json parse_json_input(std::string_view text, const std::string& path) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw_syntax_error(path, text, e);
  } catch (const nlohmann::json::exception& e) {  // a number beyond double range: out_of_range 406
    const std::string what = e.what();
    throw ImportError(path + ": " + what.substr(what.find("] ") + 2));
  }
}

}  // namespace penmime
