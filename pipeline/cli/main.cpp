// `penmime`: the command line of the pipeline (DESIGN §8). Exit 0 on success,
// 1 when the work fails, 2 on bad usage or bad input, with one line on stderr.

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <new>
#include <stdexcept>
#include <string>

#include "command.h"
#include "penmime/pipeline/file_write.h"
#include "penmime/pipeline/import_error.h"
#include "penmime/pipeline/package_writer.h"
#include "penmime/pipeline/set_edits.h"
#include "penmime/pipeline/sqlite.h"

namespace {

// The one line a failure prints: messages quote names and values from the
// input, so control characters, C0 and C1, are escaped (\x1b, \u009b), and so
// is every byte that is not part of valid UTF-8 (\x9b: a lone 0x9b is CSI on
// an 8-bit terminal); and a line longer than kMaxErrorLength loses its middle,
// not its end, where the reason is (a long path comes first).

// Length of the valid UTF-8 character at s[k] (a lead byte >= 0x80), or 0.
size_t utf8_length(const std::string& s, size_t k) {
  const auto at = [&](size_t i) { return i < s.size() ? static_cast<unsigned char>(s[i]) : 0; };
  const unsigned char c = at(k), next = at(k + 1);
  size_t n = 0;
  unsigned char low = 0x80, high = 0xbf;  // the allowed range of the second byte
  if (c >= 0xc2 && c <= 0xdf)
    n = 2;
  else if (c >= 0xe0 && c <= 0xef) {
    n = 3;
    if (c == 0xe0) low = 0xa0;   // overlong
    if (c == 0xed) high = 0x9f;  // surrogates
  } else if (c >= 0xf0 && c <= 0xf4) {
    n = 4;
    if (c == 0xf0) low = 0x90;   // overlong
    if (c == 0xf4) high = 0x8f;  // beyond U+10FFFF
  } else
    return 0;
  if (next < low || next > high) return 0;
  for (size_t i = 2; i < n; ++i)
    if ((at(k + i) & 0xc0) != 0x80) return 0;
  return n;
}

std::string escaped_controls(const std::string& message) {
  std::string line;
  for (size_t k = 0; k < message.size(); ++k) {
    const auto c = static_cast<unsigned char>(message[k]);
    const auto next = k + 1 < message.size() ? static_cast<unsigned char>(message[k + 1]) : 0;
    char escaped[8];
    if (c < 0x20 || c == 0x7f) {
      std::snprintf(escaped, sizeof escaped, "\\x%02x", c);
      line += escaped;
    } else if (c < 0x80) {
      line += char(c);
    } else if (c == 0xc2 && next >= 0x80 && next < 0xa0) {  // U+0080-U+009F in UTF-8
      std::snprintf(escaped, sizeof escaped, "\\u%04x", next);
      line += escaped;
      ++k;
    } else if (const size_t n = utf8_length(message, k)) {
      line.append(message, k, n);
      k += n - 1;
    } else {  // not UTF-8
      std::snprintf(escaped, sizeof escaped, "\\x%02x", c);
      line += escaped;
    }
  }
  return line;
}

void print_error(const std::string& message) {
  constexpr size_t kMaxErrorLength = 512, kKeptStart = 352;
  std::string line = escaped_controls(message);
  if (line.size() > kMaxErrorLength) {
    // Cut between UTF-8 characters, not inside one (continuation bytes are 10xxxxxx).
    const auto inside = [&](size_t k) { return (line[k] & 0xc0) == 0x80; };
    const std::string ellipsis = "...";  // counted: the whole line stays within the limit
    size_t head = kKeptStart, tail = line.size() - (kMaxErrorLength - kKeptStart - ellipsis.size());
    while (head > 0 && inside(head)) --head;
    while (tail < line.size() && inside(tail)) ++tail;
    line = line.substr(0, head) + ellipsis + line.substr(tail);
  }
  std::cerr << line << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace penmime::cli;
  // Beyond `ulimit -f`, write() then fails with EFBIG ("File too large"),
  // which every writer reports and cleans up after, instead of killing it.
  std::signal(SIGXFSZ, SIG_IGN);
  penmime::Temporary::remove_on_signals();
  CLI::App app{"penmime: pen-controlled, example-based character motion"};
  app.require_subcommand(1);
  CommandBody body;
  add_inspect_command(app, body);
  add_fk_command(app, body);
  add_set_command(app, body);
  add_export_command(app, body);
  add_build_command(app, body);
  add_run_command(app, body);
  add_synth_command(app, body);
  add_tablet_command(app, body);
  add_metrics_command(app, body);
  add_retarget_command(app, body);
  add_gestures_command(app, body);
  try {
    app.parse(argc, argv);
    return body();
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << app.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::ParseError& e) {
    print_error(std::string("penmime: ") + e.what() + " (see penmime --help)");
    return 2;
  } catch (const UsageError& e) {
    print_error(std::string("penmime: ") + e.what());
    return 2;
  } catch (const penmime::SetEditError& e) {
    print_error(std::string("penmime: ") + e.what());
    return 2;
  } catch (const penmime::ImportError& e) {
    print_error(e.what());
    return 2;
  } catch (const penmime::FileWriteError& e) {  // an output that cannot be written
    print_error(std::string("penmime: ") + e.what());
    return 2;
  } catch (const penmime::ExportError& e) {
    print_error(std::string("penmime: ") + e.what());
    return 2;
  } catch (const penmime::DatabaseError& e) {  // a set that cannot be read, or written (disk full)
    print_error(std::string("penmime: ") + e.what());
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {  // a path the system refuses
    print_error("penmime: " + e.code().message() + ": " + e.path1().string());
    return 2;
  } catch (const std::bad_alloc&) {  // bounds keep inputs small; this is the last guard
    print_error("penmime: not enough memory for this input");
    return 2;
  } catch (const std::length_error&) {
    print_error("penmime: the input asks for more memory than there is");
    return 2;
  } catch (const std::exception& e) {
    print_error(std::string("penmime: ") + e.what());
    return 1;
  }
}
