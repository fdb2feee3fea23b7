#include "camera.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace penmime::editor {

Eigen::Vector3f Camera::eye() const {
  const Eigen::Vector3f back(std::sin(yaw) * std::cos(pitch), std::sin(pitch),
                             std::cos(yaw) * std::cos(pitch));
  return target + distance * back;
}

Eigen::Matrix4f Camera::view() const {
  const Eigen::Vector3f e = eye();
  const Eigen::Vector3f f = (target - e).normalized();
  const Eigen::Vector3f s = f.cross(Eigen::Vector3f::UnitY()).normalized();
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(e);
  m(1, 3) = -u.dot(e);
  m(2, 3) = f.dot(e);
  return m;
}

Eigen::Matrix4f Camera::projection(float aspect) const {
  // Near and far follow the distance so that close-ups and wide shots both keep depth precision.
  const float near_plane = std::max(0.01f, distance * 0.01f), far_plane = distance * 20 + 50;
  const float f = 1.0f / std::tan(fov_y / 2);
  Eigen::Matrix4f m = Eigen::Matrix4f::Zero();
  m(0, 0) = f / aspect;
  m(1, 1) = f;
  m(2, 2) = (far_plane + near_plane) / (near_plane - far_plane);
  m(2, 3) = 2 * far_plane * near_plane / (near_plane - far_plane);
  m(3, 2) = -1;
  return m;
}

void orbit(Camera& camera, float dx, float dy) {
  camera.yaw -= dx * 0.01f;
  camera.pitch = std::clamp(camera.pitch + dy * 0.01f, -1.5f, 1.5f);
}

void pan(Camera& camera, float dx, float dy, float viewport_height) {
  // One pixel moves the target by the size of one pixel at the target's depth.
  const float metres_per_pixel =
      2 * camera.distance * std::tan(camera.fov_y / 2) / std::max(viewport_height, 1.0f);
  const Eigen::Matrix4f v = camera.view();
  const Eigen::Vector3f right = v.block<1, 3>(0, 0).transpose();
  const Eigen::Vector3f up = v.block<1, 3>(1, 0).transpose();
  camera.target += (-dx * right + dy * up) * metres_per_pixel;
}

void zoom(Camera& camera, float wheel_steps) {
  camera.distance = std::clamp(camera.distance * std::pow(0.85f, wheel_steps), 0.2f, 200.0f);
}

void frame_points(Camera& camera, std::span<const Eigen::Vector3f> points) {
  if (points.empty()) return;
  Eigen::AlignedBox3f box;
  for (const Eigen::Vector3f& p : points) box.extend(p);
  camera.target = box.center();
  const float radius = std::max(box.diagonal().norm() / 2, 0.3f);
  camera.distance = radius / std::sin(camera.fov_y / 2) * 1.1f;
}

std::optional<Eigen::Vector2f> floor_under(const Camera& camera, float aspect,
                                           const Eigen::Vector2f& ndc) {
  const Eigen::Matrix4f unproject = (camera.projection(aspect) * camera.view()).inverse();
  const auto at_depth = [&](float z) {
    const Eigen::Vector4f p = unproject * Eigen::Vector4f(ndc.x(), ndc.y(), z, 1);
    return Eigen::Vector3f(p.head<3>() / p.w());
  };
  const Eigen::Vector3f near = at_depth(-1), ray = at_depth(1) - near;
  if (ray.y() > -1e-6f * ray.norm()) return std::nullopt;  // up or along the floor
  const Eigen::Vector3f hit = near + (-near.y() / ray.y()) * ray;
  return Eigen::Vector2f(hit.x(), hit.z());
}

}  // namespace penmime::editor
