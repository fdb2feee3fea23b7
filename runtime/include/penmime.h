/* penmime C API: load a runtime package, drive figures with pen samples, read
 * their poses. Opaque handles, status codes and messages; no exception ever
 * crosses this boundary. Many figures may share one package; a package must
 * outlive its figures. Different figures may be used from different threads. */
#ifndef PENMIME_H
#define PENMIME_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pm_package pm_package;
typedef struct pm_figure pm_figure;

typedef enum pm_status {
  PM_OK = 0,
  PM_INVALID_ARGUMENT = 1, /* a null handle or pointer, a bad size */
  PM_LOAD_FAILED = 2,      /* the package is missing, corrupt or truncated */
  PM_FAILED = 3            /* anything else; the message says what */
} pm_status;

/* A pen sample (DESIGN §2): seconds, tablet mm (y toward the user),
 * pressure 0..1, tilt in degrees, buttons bit 0 = tip, in_range 0/1. */
typedef struct pm_pen_sample {
  double t;
  float x, y, pressure, tilt_x, tilt_y;
  uint32_t buttons;
  int32_t in_range;
} pm_pen_sample;

typedef struct pm_figure_state {
  const char* module; /* "locomotion", "standing", ... (DESIGN §4); static storage */
  float phase;        /* 0..1 through the current cycle */
  float root[3];      /* world position of the body root (the pelvis), metres */
  float yaw_degrees;  /* facing of the character frame; 0 = +Z, 90 = +X */
  float speed, angle, tilt, bend_stretch, duck, height; /* current parameters */
  int32_t left_contact, right_contact;
} pm_figure_state;

/* Loads a package. On failure returns PM_LOAD_FAILED and writes a one-line
 * reason into `error` (when error_size > 0). */
pm_status pm_package_load(const char* path, pm_package** out, char* error, size_t error_size);
pm_status pm_package_load_memory(const void* data, size_t size, pm_package** out, char* error,
                                 size_t error_size);
void pm_package_free(pm_package* package);
int32_t pm_package_joint_count(const pm_package* package);
/* NULL when `joint` is out of range. */
const char* pm_package_joint_name(const pm_package* package, int32_t joint);
int32_t pm_package_joint_parent(const pm_package* package, int32_t joint);

pm_status pm_figure_create(const pm_package* package, pm_figure** out);
void pm_figure_destroy(pm_figure* figure);
/* Queues samples for the next update. */
pm_status pm_figure_push_samples(pm_figure* figure, const pm_pen_sample* samples, size_t count);
pm_status pm_figure_update(pm_figure* figure, double dt);
/* World transforms of every joint as column-major 4x4 matrices: 16 floats per
 * joint, `capacity` floats available at `out`. */
pm_status pm_figure_joint_transforms(const pm_figure* figure, float* out, size_t capacity);
pm_status pm_figure_get_state(const pm_figure* figure, pm_figure_state* out);

/* The pen mode (DESIGN §7): relative, the default, moves the figure with the
 * pen's motion; absolute sends it to the floor point under the pen's tip.
 * The pen's barrel button toggles it too. `mode` is one of these (an int, so
 * that any other value a C caller passes is refused, not undefined). */
enum { PM_PEN_RELATIVE = 0, PM_PEN_ABSOLUTE = 1 };
pm_status pm_figure_set_pen_mode(pm_figure* figure, int32_t mode);
/* 1: ignore the small tilt and light pressure new users make unawares (the
 * intent filter); 0: off. The package's config `intent_filter` by default. */
pm_status pm_figure_set_intent_filter(pm_figure* figure, int32_t on);

#ifdef __cplusplus
}
#endif

#endif /* PENMIME_H */
