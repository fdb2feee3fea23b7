#pragma once
// The viewport camera: orbits a target point (Blender-like orbit / pan / zoom).

#include <Eigen/Core>
#include <optional>
#include <span>

namespace penmime::editor {

struct Camera {
  Eigen::Vector3f target{0, 0.9f, 0};
  float yaw = 0.7f;     // radians about +Y; 0 looks along -Z from the +Z side
  float pitch = 0.25f;  // radians above the horizon
  float distance = 4;   // metres from the target
  float fov_y = 0.8f;   // radians

  Eigen::Vector3f eye() const;
  Eigen::Matrix4f view() const;
  Eigen::Matrix4f projection(float aspect) const;
};

// The floor point (world x, z) seen at `ndc` (-1..1, y up) of a view of
// `aspect`; none above the horizon.
std::optional<Eigen::Vector2f> floor_under(const Camera& camera, float aspect,
                                           const Eigen::Vector2f& ndc);

// Mouse motion in pixels turned into camera motion.
void orbit(Camera& camera, float dx, float dy);
void pan(Camera& camera, float dx, float dy, float viewport_height);
void zoom(Camera& camera, float wheel_steps);
// Target and distance that show all of `points` (F in the viewport).
void frame_points(Camera& camera, std::span<const Eigen::Vector3f> points);

}  // namespace penmime::editor
