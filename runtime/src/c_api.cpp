// The C API (penmime.h) over penmime::Figure and the package loader. Every
// entry point catches everything: no exception crosses into C.

#include "penmime.h"

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "penmime/figure.h"
#include "penmime/package.h"

struct pm_package {
  penmime::MotionSet set;
};

struct pm_figure {
  explicit pm_figure(const penmime::MotionSet& set) : figure(set) {}
  penmime::Figure figure;
  std::vector<penmime::PenSample> pending;  // pushed, taken by the next update
};

namespace {

void write_error(const std::string& message, char* error, size_t error_size) {
  if (!error || error_size == 0) return;
  const size_t n = std::min(message.size(), error_size - 1);
  std::memcpy(error, message.data(), n);
  error[n] = '\0';
}

pm_status finish_load(penmime::PackageLoadResult&& result, pm_package** out, char* error,
                      size_t error_size) {
  if (!result) {
    write_error(result.error, error, error_size);
    return PM_LOAD_FAILED;
  }
  *out = new pm_package{std::move(*result.set)};
  return PM_OK;
}

template <typename Body>
pm_status guarded(Body body) {
  try {
    return body();
  } catch (...) {
    return PM_FAILED;
  }
}

}  // namespace

extern "C" {

pm_status pm_package_load(const char* path, pm_package** out, char* error, size_t error_size) {
  if (!path || !out) return PM_INVALID_ARGUMENT;
  return guarded(
      [&] { return finish_load(penmime::load_package_file(path), out, error, error_size); });
}

pm_status pm_package_load_memory(const void* data, size_t size, pm_package** out, char* error,
                                 size_t error_size) {
  if (!data || !out) return PM_INVALID_ARGUMENT;
  return guarded([&] {
    return finish_load(penmime::load_package(static_cast<const uint8_t*>(data), size), out, error,
                       error_size);
  });
}

void pm_package_free(pm_package* package) {
  delete package;
}

int32_t pm_package_joint_count(const pm_package* package) {
  return package ? package->set.skeleton.joint_count() : 0;
}

const char* pm_package_joint_name(const pm_package* package, int32_t joint) {
  if (!package || joint < 0 || joint >= package->set.skeleton.joint_count()) return nullptr;
  return package->set.skeleton.names[joint].c_str();
}

int32_t pm_package_joint_parent(const pm_package* package, int32_t joint) {
  if (!package || joint < 0 || joint >= package->set.skeleton.joint_count()) return -1;
  return package->set.skeleton.parents[joint];
}

pm_status pm_figure_create(const pm_package* package, pm_figure** out) {
  if (!package || !out) return PM_INVALID_ARGUMENT;
  return guarded([&] {
    *out = new pm_figure(package->set);
    return PM_OK;
  });
}

void pm_figure_destroy(pm_figure* figure) {
  delete figure;
}

pm_status pm_figure_push_samples(pm_figure* figure, const pm_pen_sample* samples, size_t count) {
  if (!figure || (!samples && count > 0)) return PM_INVALID_ARGUMENT;
  return guarded([&] {
    for (size_t i = 0; i < count; ++i) {
      const pm_pen_sample& s = samples[i];
      figure->pending.push_back(
          {s.t, s.x, s.y, s.pressure, s.tilt_x, s.tilt_y, s.buttons, s.in_range != 0});
    }
    return PM_OK;
  });
}

pm_status pm_figure_update(pm_figure* figure, double dt) {
  if (!figure || !(dt >= 0)) return PM_INVALID_ARGUMENT;
  return guarded([&] {
    figure->figure.update(dt, figure->pending);
    figure->pending.clear();
    return PM_OK;
  });
}

pm_status pm_figure_joint_transforms(const pm_figure* figure, float* out, size_t capacity) {
  if (!figure || !out) return PM_INVALID_ARGUMENT;
  const auto world = figure->figure.world_transforms();
  if (capacity < world.size() * 16) return PM_INVALID_ARGUMENT;
  for (size_t j = 0; j < world.size(); ++j)
    std::memcpy(out + 16 * j, world[j].matrix().data(), 16 * sizeof(float));  // Eigen: column-major
  return PM_OK;
}

pm_status pm_figure_get_state(const pm_figure* figure, pm_figure_state* out) {
  if (!figure || !out) return PM_INVALID_ARGUMENT;
  const penmime::Figure& f = figure->figure;
  using penmime::Parameter;
  const auto& p = f.parameters();
  const Eigen::Vector3f root = f.root_position();
  const auto contacts = f.contacts();
  *out = pm_figure_state{penmime::module_name(f.module()).data(),
                         f.phase(),
                         {root.x(), root.y(), root.z()},
                         f.character_frame().yaw * 180.0f / 3.14159265f,
                         p[int(Parameter::speed)],
                         p[int(Parameter::angle)],
                         p[int(Parameter::tilt)],
                         p[int(Parameter::bend_stretch)],
                         p[int(Parameter::duck)],
                         p[int(Parameter::height)],
                         contacts[0],
                         contacts[1]};
  return PM_OK;
}

pm_status pm_figure_set_pen_mode(pm_figure* figure, int32_t mode) {
  if (!figure || (mode != PM_PEN_RELATIVE && mode != PM_PEN_ABSOLUTE)) return PM_INVALID_ARGUMENT;
  figure->figure.set_pen_mode(mode == PM_PEN_ABSOLUTE ? penmime::PenMode::absolute
                                                      : penmime::PenMode::relative);
  return PM_OK;
}

pm_status pm_figure_set_intent_filter(pm_figure* figure, int32_t on) {
  if (!figure || (on != 0 && on != 1)) return PM_INVALID_ARGUMENT;
  figure->figure.set_intent_filter(on == 1);
  return PM_OK;
}

}  // extern "C"
