// penmime-editor [SET.pmset.sqlite] [--headless] [--pen TRACE.pen.csv]
//                [--screenshot OUT.png] [--frames N] [--size WxH] [--input EVENTS.jsonl]

#include <CLI/CLI.hpp>
#include <cstdio>

#include "editor_app.h"
#include "penmime/pipeline/error_line.h"

int main(int argc, char** argv) {
  penmime::editor::AppOptions options;
  std::string size;
  CLI::App app{"penmime-editor: author and preview a penmime motion set"};
  app.add_option("set", options.set_path, "motion set to open (*.pmset.sqlite)");
  app.add_option("--screenshot", options.screenshot,
                 "render --frames frames of the first example playing, write this PNG and quit "
                 "(for tests; needs a display, e.g. xvfb-run)");
  app.add_option("--pen", options.pen,
                 "drive the pen preview's figure with this trace (*.pen.csv), 1/60 s of trace "
                 "time a frame");
  app.add_option("--input", options.input,
                 "headless: play these mouse and key events (JSON lines, each at a frame), "
                 "taking the screenshots and state reports they ask for");
  app.add_flag("--headless", options.headless,
               "no visible window, no vsync, the default layout; quit after --frames frames "
               "and print the frame times as JSON (for tests; needs a display, e.g. xvfb-run)");
  app.add_option("--frames", options.frames, "frames to render before the screenshot")
      ->check(CLI::PositiveNumber);
  app.add_option("--size", size, "window size as WIDTHxHEIGHT (default 1280x720)");
  CLI11_PARSE(app, argc, argv);
  // Beyond 16384 a side, past what GL renderbuffers commonly hold, the X
  // server refuses the window with an error of its own.
  constexpr int kMinSide = 64, kMaxSide = 16384;
  const auto side = [&](int n) { return n >= kMinSide && n <= kMaxSide; };
  if (!size.empty() && (std::sscanf(size.c_str(), "%dx%d", &options.width, &options.height) != 2 ||
                        !side(options.width) || !side(options.height))) {
    std::fprintf(stderr, "%s\n",
                 penmime::escaped_controls("penmime-editor: --size " + size +
                                           ": expected WIDTHxHEIGHT, from 64x64 to 16384x16384")
                     .c_str());
    return 2;
  }
  return penmime::editor::run_editor(options);
}
