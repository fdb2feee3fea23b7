#include "penmime/pipeline/json_input.h"

#include <algorithm>

#include "penmime/pipeline/import_error.h"

namespace penmime {
namespace {

// "path:line: reason" from nlohmann's parse error, whose byte offset locates it.
int line_at(std::string_view text, size_t offset) {
  const size_t end = std::min(offset, text.size());
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + end, '\n'));
}

[[noreturn]] void throw_syntax_error(const std::string& path, std::string_view text,
                                     const nlohmann::json::parse_error& e) {
  const int line = line_at(text, e.byte);
  std::string reason = e.what();
  const size_t colon = reason.find(": ", reason.find("parse error"));
  if (colon != std::string::npos) reason = reason.substr(colon + 2);
  throw_import_error(path, line, reason);
}

}  // namespace

size_t too_deep_at(std::string_view json) {
  int depth = 0;
  bool in_string = false;
  for (size_t i = 0; i < json.size(); ++i) {
    const char c = json[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) return i;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return std::string_view::npos;
}

std::string stored_json_problem(std::string_view text) {
  if (text.size() > kMaxStoredJsonBytes)
    return "is " + std::to_string(text.size()) + " bytes, more than the " +
           std::to_string(kMaxStoredJsonBytes) + " a set's JSON may be";
  if (too_deep_at(text) != std::string_view::npos)
    return "nests deeper than " + std::to_string(kMaxJsonDepth) + " levels";
  if (!nlohmann::json::accept(text)) return "is not JSON";
  return "";
}

nlohmann::json parse_json_input(std::string_view text, const std::string& path) {
  // nlohmann stops at a NUL as at the end, and skips a byte-order mark: a
  // reader has taken the file's own already (without_bom).
  if (const size_t nul = text.find('\0'); nul != std::string_view::npos)
    throw_import_error(path, line_at(text, nul), "a NUL byte, which JSON text never holds");
  if (text.starts_with("\xEF\xBB\xBF")) throw_import_error(path, 1, "a second byte-order mark");
  if (const size_t at = too_deep_at(text); at != std::string_view::npos)
    throw_import_error(path, line_at(text, at),
                       "the JSON nests deeper than " + std::to_string(kMaxJsonDepth) + " levels");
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
