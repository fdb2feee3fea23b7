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
#include "penmime/pipeline/error_line.h"
#include "penmime/pipeline/file_write.h"
#include "penmime/pipeline/import_error.h"
#include "penmime/pipeline/package_writer.h"
#include "penmime/pipeline/set_edits.h"
#include "penmime/pipeline/sqlite.h"

namespace {

// The one line a failure prints, its control characters and bytes that are
// not UTF-8 escaped (escaped_controls); a line longer than kMaxErrorLength
// loses its middle, not its end, where the reason is (a long path comes first).
void print_error(const std::string& message) {
  constexpr size_t kMaxErrorLength = 512, kKeptStart = 352;
  std::string line = penmime::escaped_controls(message);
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
