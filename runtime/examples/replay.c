/* Loads a package, replays a pen trace at 60 fps and prints the pelvis's path
 * every half second: the C API (penmime.h).
 *   replay_c SET.pmpkg TRACE.pen.csv */

#include <penmime.h>
#include <stdio.h>

/* Reads the next sample of a pen trace (DESIGN §2); 0 at the end. */
static int next_sample(FILE* f, pm_pen_sample* s) {
  char line[256];
  while (fgets(line, sizeof line, f)) {
    unsigned buttons;
    int in_range;
    if (sscanf(line, "%lf,%f,%f,%f,%f,%f,%u,%d", &s->t, &s->x, &s->y, &s->pressure, &s->tilt_x,
               &s->tilt_y, &buttons, &in_range) == 8) {
      s->buttons = buttons;
      s->in_range = in_range;
      return 1;
    }
  }
  return 0;
}

int main(int argc, char** argv) {
  char error[256];
  pm_package* package = NULL;
  pm_figure* figure = NULL;
  pm_figure_state state;
  pm_pen_sample sample;
  FILE* trace;
  int have, frame;
  double start;
  if (argc != 3) {
    fprintf(stderr, "usage: replay_c SET.pmpkg TRACE.pen.csv\n");
    return 2;
  }
  if (pm_package_load(argv[1], &package, error, sizeof error) != PM_OK) {
    fprintf(stderr, "%s: %s\n", argv[1], error);
    return 2;
  }
  trace = fopen(argv[2], "r");
  if (!trace || pm_figure_create(package, &figure) != PM_OK) {
    fprintf(stderr, "%s: cannot open\n", argv[2]);
    return 2;
  }
  have = next_sample(trace, &sample);
  start = have ? sample.t : 0;
  for (frame = 1; have || frame <= 60; ++frame) {
    while (have && sample.t <= start + frame / 60.0) {
      pm_figure_push_samples(figure, &sample, 1);
      have = next_sample(trace, &sample);
    }
    pm_figure_update(figure, 1 / 60.0);
    if (frame % 30 == 0 && pm_figure_get_state(figure, &state) == PM_OK)
      printf("%.2f %s %.3f %.3f %.3f\n", frame / 60.0, state.module, state.root[0], state.root[1],
             state.root[2]);
  }
  fclose(trace);
  pm_figure_destroy(figure);
  pm_package_free(package);
  return 0;
}
