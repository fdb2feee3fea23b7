#include "renderer.h"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace penmime::editor {
namespace {

const char* const kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
uniform mat4 model;
uniform mat4 view_projection;
out vec3 world_normal;
out vec3 world_position;
void main() {
  vec4 w = model * vec4(position, 1.0);
  world_position = w.xyz;
  world_normal = mat3(model) * normal;
  gl_Position = view_projection * w;
}
)";

// Lit surfaces: a key light plus a sky/ground ambient; unlit lines fade with
// distance so that the grid does not alias into noise at the horizon.
const char* const kFragmentShader = R"(#version 330 core
in vec3 world_normal;
in vec3 world_position;
uniform vec3 color;
uniform int lit;
uniform vec3 eye;
out vec4 out_color;
void main() {
  if (lit == 1) {
    vec3 n = normalize(world_normal);
    vec3 key = normalize(vec3(0.4, 0.9, 0.5));
    float diffuse = max(dot(n, key), 0.0);
    float sky = 0.5 + 0.5 * n.y;
    vec3 v = normalize(eye - world_position);
    float rim = pow(1.0 - max(dot(n, v), 0.0), 3.0);
    out_color = vec4(color * (0.25 + 0.25 * sky + 0.6 * diffuse) + 0.15 * rim, 1.0);
  } else {
    float fade = clamp(1.0 - length(world_position.xz - eye.xz) / 25.0, 0.0, 1.0);
    out_color = vec4(color, fade);
  }
}
)";

struct Vertex {
  float position[3];
  float normal[3];
};

Vertex vertex(const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
  return {{p.x(), p.y(), p.z()}, {n.x(), n.y(), n.z()}};
}

std::vector<Vertex> sphere_triangles(int slices, int stacks) {
  auto point = [&](int i, int k) {
    const float theta = std::numbers::pi_v<float> * k / stacks;
    const float phi = 2 * std::numbers::pi_v<float> * i / slices;
    return Eigen::Vector3f(std::sin(theta) * std::cos(phi), std::cos(theta),
                           std::sin(theta) * std::sin(phi));
  };
  std::vector<Vertex> out;
  for (int k = 0; k < stacks; ++k)
    for (int i = 0; i < slices; ++i)
      for (auto [a, b] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 0}, {1, 1}, {0, 1}}) {
        const Eigen::Vector3f p = point(i + a, k + b);
        out.push_back(vertex(p, p));
      }
  return out;
}

// Radius 1, from y = 0 to y = 1, without caps (spheres close the capsule).
std::vector<Vertex> cylinder_triangles(int slices) {
  std::vector<Vertex> out;
  for (int i = 0; i < slices; ++i)
    for (auto [a, y] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 0}, {1, 1}, {0, 1}}) {
      const float phi = 2 * std::numbers::pi_v<float> * (i + a) / slices;
      const Eigen::Vector3f n(std::cos(phi), 0, std::sin(phi));
      out.push_back(vertex(n + Eigen::Vector3f(0, float(y), 0), n));
    }
  return out;
}

std::vector<Vertex> grid_lines(int half_extent) {
  std::vector<Vertex> out;
  const Eigen::Vector3f up = Eigen::Vector3f::UnitY();
  const float e = static_cast<float>(half_extent);
  for (int i = -half_extent; i <= half_extent; ++i) {
    if (i == 0) continue;  // the axes are drawn in colour
    out.push_back(vertex({float(i), 0, -e}, up));
    out.push_back(vertex({float(i), 0, e}, up));
    out.push_back(vertex({-e, 0, float(i)}, up));
    out.push_back(vertex({e, 0, float(i)}, up));
  }
  return out;
}

}  // namespace

Renderer::Renderer() : program_(link_program(kVertexShader, kFragmentShader)) {
  auto upload = [](const std::vector<Vertex>& vertices, GLenum mode) {
    Mesh m;
    m.mode = mode;
    m.count = static_cast<GLsizei>(vertices.size());
    glGenVertexArrays(1, &m.vao);
    glBindVertexArray(m.vao);
    glGenBuffers(1, &m.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
    glBufferData(GL_ARRAY_BUFFER, vertices.size() * sizeof(Vertex), vertices.data(),
                 GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<void*>(offsetof(Vertex, normal)));
    glBindVertexArray(0);
    return m;
  };
  sphere_ = upload(sphere_triangles(16, 10), GL_TRIANGLES);
  cylinder_ = upload(cylinder_triangles(16), GL_TRIANGLES);
  grid_ = upload(grid_lines(20), GL_LINES);
  axes_ = upload({vertex({-20, 0, 0}, {0, 1, 0}), vertex({20, 0, 0}, {0, 1, 0})}, GL_LINES);
}

Renderer::~Renderer() {
  for (Mesh* m : {&sphere_, &cylinder_, &grid_, &axes_}) {
    glDeleteBuffers(1, &m->vbo);
    glDeleteVertexArrays(1, &m->vao);
  }
  glDeleteFramebuffers(1, &framebuffer_);
  glDeleteTextures(1, &color_);
  glDeleteRenderbuffers(1, &depth_);
  glDeleteProgram(program_);
}

void Renderer::resize(int width, int height) {
  if (width == width_ && height == height_ && framebuffer_) return;
  width_ = width;
  height_ = height;
  if (!framebuffer_) {
    glGenFramebuffers(1, &framebuffer_);
    glGenTextures(1, &color_);
    glGenRenderbuffers(1, &depth_);
  }
  glBindTexture(GL_TEXTURE_2D, color_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
}

void Renderer::draw(const Mesh& mesh, const Eigen::Matrix4f& model, const Eigen::Vector3f& color,
                    bool lit) {
  glUniformMatrix4fv(glGetUniformLocation(program_, "model"), 1, GL_FALSE, model.data());
  glUniform3fv(glGetUniformLocation(program_, "color"), 1, color.data());
  glUniform1i(glGetUniformLocation(program_, "lit"), lit ? 1 : 0);
  glBindVertexArray(mesh.vao);
  glDrawArrays(mesh.mode, 0, mesh.count);
}

void Renderer::draw_figure(const FigureDrawing& figure) {
  const Eigen::Vector3f bone_color(0.85f, 0.82f, 0.76f), contact_color(1.0f, 0.55f, 0.15f);
  const float radius = 0.022f;
  // A joint on no bone (a static root left behind by its animated child) is not drawn.
  std::vector<bool> on_bone(figure.joints.size(), false);
  for (size_t j = 0; j < figure.joints.size(); ++j)
    if (figure.parents[j] >= 0) on_bone[j] = on_bone[figure.parents[j]] = true;
  for (size_t j = 0; j < figure.joints.size(); ++j) {
    if (!on_bone[j]) continue;
    const bool hot = j < figure.highlighted.size() && figure.highlighted[j];
    Eigen::Affine3f ball = Eigen::Translation3f(figure.joints[j]) *
                           Eigen::Scaling(hot ? radius * 1.8f : radius * 1.25f);
    draw(sphere_, ball.matrix(), hot ? contact_color : bone_color, true);
    const int p = figure.parents[j];
    if (p < 0) continue;
    const Eigen::Vector3f bone = figure.joints[j] - figure.joints[p];
    const float length = bone.norm();
    if (length < 1e-4f) continue;
    // The unit cylinder runs along +Y: turn +Y onto the bone.
    const Eigen::Quaternionf turn =
        Eigen::Quaternionf::FromTwoVectors(Eigen::Vector3f::UnitY(), bone / length);
    const Eigen::Affine3f capsule = Eigen::Translation3f(figure.joints[p]) * turn *
                                    Eigen::Scaling(Eigen::Vector3f(radius, length, radius));
    draw(cylinder_, capsule.matrix(), bone_color, true);
  }
}

GLuint Renderer::render(const Camera& camera, const FigureDrawing& figure, int width, int height) {
  resize(width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glViewport(0, 0, width, height);
  glClearColor(0.16f, 0.17f, 0.19f, 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glUseProgram(program_);
  const Eigen::Matrix4f view_projection =
      camera.projection(float(width) / float(std::max(height, 1))) * camera.view();
  glUniformMatrix4fv(glGetUniformLocation(program_, "view_projection"), 1, GL_FALSE,
                     view_projection.data());
  const Eigen::Vector3f eye = camera.eye();
  glUniform3fv(glGetUniformLocation(program_, "eye"), 1, eye.data());

  draw(grid_, Eigen::Matrix4f::Identity(), {0.36f, 0.37f, 0.40f}, false);
  draw(axes_, Eigen::Matrix4f::Identity(), {0.75f, 0.25f, 0.25f}, false);  // X
  Eigen::Affine3f z_axis(
      Eigen::AngleAxisf(-std::numbers::pi_v<float> / 2, Eigen::Vector3f::UnitY()));
  draw(axes_, z_axis.matrix(), {0.25f, 0.40f, 0.85f}, false);  // Z
  draw_figure(figure);

  glBindVertexArray(0);
  glUseProgram(0);
  glDisable(GL_DEPTH_TEST);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return color_;
}

}  // namespace penmime::editor
