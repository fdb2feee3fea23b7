// `penmime`: the command line of the pipeline (DESIGN §8). Exit 0 on success,
// 1 when the work fails, 2 on bad usage or bad input, with one line on stderr.

#include <cstdio>
#include <iostream>

#include "command.h"
#include "penmime/pipeline/file_write.h"
#include "penmime/pipeline/import_error.h"
#include "penmime/pipeline/set_edits.h"
#include "penmime/pipeline/sqlite.h"

int main(int argc, char** argv) {
  using namespace penmime::cli;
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
    std::cerr << "penmime: " << e.what() << " (see penmime --help)\n";
    return 2;
  } catch (const UsageError& e) {
    std::cerr << "penmime: " << e.what() << "\n";
    return 2;
  } catch (const penmime::SetEditError& e) {
    std::cerr << "penmime: " << e.what() << "\n";
    return 2;
  } catch (const penmime::ImportError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const penmime::FileWriteError& e) {  // an output that cannot be written
    std::cerr << "penmime: " << e.what() << "\n";
    return 2;
  } catch (const penmime::DatabaseError& e) {  // a set that cannot be read, or written (disk full)
    std::cerr << "penmime: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "penmime: " << e.what() << "\n";
    return 1;
  }
}
