// Loads a package, replays a pen trace at 60 fps and prints the pelvis's path
// every half second: the C++ API in a few lines.
//   replay_cpp SET.pmpkg TRACE.pen.csv

#include <penmime/figure.h>
#include <penmime/package.h>
#include <penmime/pen_trace.h>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: replay_cpp SET.pmpkg TRACE.pen.csv\n");
    return 2;
  }
  const penmime::PackageLoadResult package = penmime::load_package_file(argv[1]);
  if (!package) return std::fprintf(stderr, "%s: %s\n", argv[1], package.error.c_str()), 2;
  const penmime::PenTraceResult trace = penmime::read_pen_trace(argv[2]);
  if (!trace) return std::fprintf(stderr, "%s\n", trace.error.c_str()), 2;

  penmime::Figure figure(*package.set);
  const double dt = 1.0 / 60;
  const double start = trace.samples.empty() ? 0 : trace.samples.front().t;
  size_t next = 0;
  for (int frame = 1; next < trace.samples.size() || frame <= 60; ++frame) {
    const size_t first = next;
    while (next < trace.samples.size() && trace.samples[next].t <= start + frame * dt) ++next;
    figure.update(dt, std::span(trace.samples).subspan(first, next - first));
    if (frame % 30 == 0) {
      const Eigen::Vector3f root = figure.root_position();
      std::printf("%.2f %s %.3f %.3f %.3f\n", figure.time(),
                  std::string(penmime::module_name(figure.module())).c_str(), root.x(), root.y(),
                  root.z());
    }
  }
  return 0;
}
