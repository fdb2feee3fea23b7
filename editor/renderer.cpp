#include "renderer.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <utility>

namespace penmime::editor {
namespace {

constexpr float kBackground[3] = {0.16f, 0.17f, 0.19f};

// Lit surfaces: a key light plus a sky/ground ambient and a rim.
const char* const kLitFragmentShader = R"(#version 330 core
in vec3 world_normal;
in vec3 world_position;
in vec3 surface_color;
uniform vec3 eye;
out vec4 out_color;
void main() {
  vec3 n = normalize(world_normal);
  vec3 key = normalize(vec3(0.4, 0.9, 0.5));
  float diffuse = max(dot(n, key), 0.0);
  float sky = 0.5 + 0.5 * n.y;
  vec3 v = normalize(eye - world_position);
  float edge = 1.0 - max(dot(n, v), 0.0);
  float rim = edge * edge * edge;
  out_color = vec4(surface_color * (0.25 + 0.25 * sky + 0.6 * diffuse) + 0.15 * rim, 1.0);
}
)";

// The figure's shadow on the floor: flat and translucent, each pixel
// darkened once (the stencil), however many parts cover it.
const char* const kShadowFragmentShader = R"(#version 330 core
out vec4 out_color;
void main() { out_color = vec4(0.0, 0.0, 0.0, 0.3); }
)";

// One instance per bone or joint ball: the unit ball's lower half is moved to
// `a`, its upper half to `b`, and the ring between them becomes the side.
const char* const kCapsuleVertexShader = R"(#version 330 core
layout(location = 0) in vec3 unit;
layout(location = 1) in float end;
layout(location = 2) in vec4 a_radius;
layout(location = 3) in vec3 b;
layout(location = 4) in vec3 color;
uniform mat4 view_projection;
out vec3 world_normal;
out vec3 world_position;
out vec3 surface_color;
void main() {
  vec3 a = a_radius.xyz;
  float len = length(b - a);
  vec3 y = len > 1e-5 ? (b - a) / len : vec3(0.0, 1.0, 0.0);
  vec3 helper = abs(y.y) < 0.99 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
  vec3 x = normalize(cross(helper, y));
  vec3 n = mat3(x, y, cross(x, y)) * unit;
  world_normal = n;
  world_position = mix(a, b, end) + a_radius.w * n;
  surface_color = color;
  gl_Position = view_projection * vec4(world_position, 1.0);
}
)";

// Linear blend skinning; joint matrices (world * inverse bind) are four
// RGBA32F texels each in a texture buffer, so any joint count fits.
const char* const kMeshVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in uvec4 joints;
layout(location = 3) in vec4 weights;
uniform samplerBuffer joint_matrices;
uniform mat4 view_projection;
uniform vec3 color;
out vec3 world_normal;
out vec3 world_position;
out vec3 surface_color;
mat4 joint_matrix(uint j) {
  int t = int(j) * 4;
  return mat4(texelFetch(joint_matrices, t), texelFetch(joint_matrices, t + 1),
              texelFetch(joint_matrices, t + 2), texelFetch(joint_matrices, t + 3));
}
void main() {
  mat4 skin = weights.x * joint_matrix(joints.x) + weights.y * joint_matrix(joints.y) +
              weights.z * joint_matrix(joints.z) + weights.w * joint_matrix(joints.w);
  vec4 w = skin * vec4(position, 1.0);
  world_position = w.xyz;
  world_normal = mat3(skin) * normal;
  surface_color = color;
  gl_Position = view_projection * w;
}
)";

// Unlit lines fade with distance so that the grid does not alias into noise at the horizon.
const char* const kLineVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 color;
uniform mat4 view_projection;
out vec3 world_position;
out vec3 line_color;
void main() {
  world_position = position;
  line_color = color;
  gl_Position = view_projection * vec4(position, 1.0);
}
)";
const char* const kLineFragmentShader = R"(#version 330 core
in vec3 world_position;
in vec3 line_color;
uniform vec3 eye;
out vec4 out_color;
void main() {
  float fade = clamp(1.0 - length(world_position.xz - eye.xz) / 25.0, 0.0, 1.0);
  out_color = vec4(line_color, fade);
}
)";

// Two tessellations of the unit capsule. A bone a few pixels thick (the
// figure framed whole) shows no facet at 8 sides, 2 rings per half (64
// triangles; at most a third of a pixel off the round one at 4 px radius); a
// close-up gets 12 sides, 4 rings per half (192). On a software rasteriser
// every triangle costs, however small.
struct CapsuleDetail {
  int slices, half_rings;
};
constexpr CapsuleDetail kCoarseCapsule{8, 2}, kFineCapsule{12, 4};
constexpr float kFineCapsuleFromPixels = 6;  // on-screen bone radius where the fine mesh starts

struct CapsuleVertex {
  float unit[3];
  float end;
};

struct LineVertex {
  float position[3];
  float color[3];
};

// Appends one capsule's mesh; indices count from the first vertex appended.
void capsule_mesh(CapsuleDetail detail, std::vector<CapsuleVertex>& vertices,
                  std::vector<uint16_t>& indices) {
  const auto [slices, half_rings] = detail;
  const int first = int(vertices.size());
  // Rings from the lower pole to the upper one; the equator twice (end 0 and end 1).
  const int rings = 2 * (half_rings + 1);
  for (int r = 0; r < rings; ++r) {
    const int upper = r > half_rings;
    const float latitude = std::numbers::pi_v<float> / 2 *
                           (float(upper ? r - half_rings - 1 : r) / half_rings - (upper ? 0 : 1));
    for (int i = 0; i < slices; ++i) {
      const float longitude = 2 * std::numbers::pi_v<float> * i / slices;
      vertices.push_back({{std::cos(latitude) * std::cos(longitude), std::sin(latitude),
                           std::cos(latitude) * std::sin(longitude)},
                          float(upper)});
    }
  }
  auto at = [&](int r, int i) { return uint16_t(first + r * slices + i % slices); };
  for (int r = 0; r + 1 < rings; ++r)
    for (int i = 0; i < slices; ++i) {
      // Counter-clockwise seen from outside; the pole rings are single points.
      if (r > 0) indices.insert(indices.end(), {at(r, i), at(r + 1, i), at(r, i + 1)});
      if (r + 2 < rings)
        indices.insert(indices.end(), {at(r, i + 1), at(r + 1, i), at(r + 1, i + 1)});
    }
}

void add_line(std::vector<LineVertex>& out, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
              const Eigen::Vector3f& c) {
  out.push_back({{a.x(), a.y(), a.z()}, {c.x(), c.y(), c.z()}});
  out.push_back({{b.x(), b.y(), b.z()}, {c.x(), c.y(), c.z()}});
}

// Ground grid, 1 m squares, with the X axis in red and the Z axis in blue.
std::vector<LineVertex> ground_lines(int half_extent) {
  std::vector<LineVertex> out;
  const Eigen::Vector3f grey(0.36f, 0.37f, 0.40f);
  const float e = static_cast<float>(half_extent);
  for (int i = -half_extent; i <= half_extent; ++i) {
    if (i == 0) continue;
    add_line(out, {float(i), 0, -e}, {float(i), 0, e}, grey);
    add_line(out, {-e, 0, float(i)}, {e, 0, float(i)}, grey);
  }
  add_line(out, {-e, 0, 0}, {e, 0, 0}, {0.75f, 0.25f, 0.25f});
  add_line(out, {0, 0, -e}, {0, 0, e}, {0.25f, 0.40f, 0.85f});
  return out;
}

template <typename T>
GLuint static_buffer(GLenum target, const std::vector<T>& data) {
  GLuint buffer = 0;
  glGenBuffers(1, &buffer);
  glBindBuffer(target, buffer);
  glBufferData(target, data.size() * sizeof(T), data.data(), GL_STATIC_DRAW);
  return buffer;
}

void float_attribute(GLuint location, int size, GLsizei stride, size_t offset, GLuint divisor = 0) {
  glEnableVertexAttribArray(location);
  glVertexAttribPointer(location, size, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<const void*>(offset));
  glVertexAttribDivisor(location, divisor);
}

const Eigen::Vector3f kBoneColor(0.85f, 0.82f, 0.76f), kContactColor(1.0f, 0.55f, 0.15f),
    kMeshColor(0.80f, 0.78f, 0.74f);
constexpr float kBoneRadius = 0.022f;

// Projects the world onto the floor along the key light (kLitFragmentShader's
// direction), a millimetre up so that it does not fight the grid.
Eigen::Matrix4f floor_shadow() {
  const Eigen::Vector3f light = Eigen::Vector3f(0.4f, 0.9f, 0.5f).normalized();
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m(0, 1) = -light.x() / light.y();
  m(1, 1) = 0;
  m(1, 3) = 0.001f;
  m(2, 1) = -light.z() / light.y();
  return m;
}

}  // namespace

Renderer::Renderer() {
  auto program = [](const char* vs, const char* fs) {
    Program p;
    p.id = link_program(vs, fs);
    p.view_projection = glGetUniformLocation(p.id, "view_projection");
    p.eye = glGetUniformLocation(p.id, "eye");
    p.color = glGetUniformLocation(p.id, "color");
    p.joint_matrices = glGetUniformLocation(p.id, "joint_matrices");
    return p;
  };
  capsule_program_ = program(kCapsuleVertexShader, kLitFragmentShader);
  mesh_program_ = program(kMeshVertexShader, kLitFragmentShader);
  line_program_ = program(kLineVertexShader, kLineFragmentShader);
  capsule_shadow_program_ = program(kCapsuleVertexShader, kShadowFragmentShader);
  mesh_shadow_program_ = program(kMeshVertexShader, kShadowFragmentShader);

  std::vector<CapsuleVertex> vertices;
  std::vector<uint16_t> indices;
  capsule_mesh(kCoarseCapsule, vertices, indices);
  coarse_capsule_index_count_ = static_cast<GLsizei>(indices.size());
  capsule_mesh(kFineCapsule, vertices, indices);
  fine_capsule_index_count_ = static_cast<GLsizei>(indices.size()) - coarse_capsule_index_count_;
  glGenVertexArrays(1, &capsule_vao_);
  glBindVertexArray(capsule_vao_);
  capsule_vertices_ = static_buffer(GL_ARRAY_BUFFER, vertices);
  float_attribute(0, 3, sizeof(CapsuleVertex), offsetof(CapsuleVertex, unit));
  float_attribute(1, 1, sizeof(CapsuleVertex), offsetof(CapsuleVertex, end));
  capsule_indices_ = static_buffer(GL_ELEMENT_ARRAY_BUFFER, indices);
  glGenBuffers(1, &instance_buffer_);
  glBindBuffer(GL_ARRAY_BUFFER, instance_buffer_);
  float_attribute(2, 4, sizeof(Capsule), offsetof(Capsule, a), 1);
  float_attribute(3, 3, sizeof(Capsule), offsetof(Capsule, b), 1);
  float_attribute(4, 3, sizeof(Capsule), offsetof(Capsule, color), 1);

  const std::vector<LineVertex> lines = ground_lines(20);
  line_vertex_count_ = static_cast<GLsizei>(lines.size());
  glGenVertexArrays(1, &lines_vao_);
  glBindVertexArray(lines_vao_);
  lines_buffer_ = static_buffer(GL_ARRAY_BUFFER, lines);
  float_attribute(0, 3, sizeof(LineVertex), offsetof(LineVertex, position));
  float_attribute(1, 3, sizeof(LineVertex), offsetof(LineVertex, color));
  glBindVertexArray(0);
}

Renderer::~Renderer() {
  release_mesh();
  for (GLuint b : {capsule_vertices_, capsule_indices_, instance_buffer_, lines_buffer_})
    glDeleteBuffers(1, &b);
  for (GLuint a : {capsule_vao_, lines_vao_}) glDeleteVertexArrays(1, &a);
  for (const Program* p : {&capsule_program_, &mesh_program_, &line_program_,
                           &capsule_shadow_program_, &mesh_shadow_program_})
    glDeleteProgram(p->id);
}

void Renderer::release_mesh() {
  for (GLuint b : {skin_.vertices, skin_.indices, skin_.matrices}) glDeleteBuffers(1, &b);
  glDeleteTextures(1, &skin_.texture);
  glDeleteVertexArrays(1, &skin_.vao);
  skin_ = {};
  uploaded_mesh_.reset();
}

void Renderer::upload_mesh(const std::shared_ptr<const SkinnedMesh>& mesh) {
  release_mesh();
  // Interleaved: position, normal, joints (uint16 x 4), weights.
  struct Vertex {
    float position[3], normal[3];
    uint16_t joints[4];
    float weights[4];
  };
  std::vector<Vertex> vertices(mesh->vertex_count());
  for (size_t v = 0; v < vertices.size(); ++v) {
    Vertex& out = vertices[v];
    for (int k = 0; k < 3; ++k) out.position[k] = mesh->positions[v][k];
    for (int k = 0; k < 3; ++k) out.normal[k] = mesh->normals[v][k];
    for (int k = 0; k < 4; ++k) out.joints[k] = mesh->joints[v][k];
    for (int k = 0; k < 4; ++k) out.weights[k] = mesh->weights[v][k];
  }
  glGenVertexArrays(1, &skin_.vao);
  glBindVertexArray(skin_.vao);
  skin_.vertices = static_buffer(GL_ARRAY_BUFFER, vertices);
  float_attribute(0, 3, sizeof(Vertex), offsetof(Vertex, position));
  float_attribute(1, 3, sizeof(Vertex), offsetof(Vertex, normal));
  glEnableVertexAttribArray(2);
  glVertexAttribIPointer(2, 4, GL_UNSIGNED_SHORT, sizeof(Vertex),
                         reinterpret_cast<const void*>(offsetof(Vertex, joints)));
  float_attribute(3, 4, sizeof(Vertex), offsetof(Vertex, weights));
  skin_.indices = static_buffer(GL_ELEMENT_ARRAY_BUFFER, mesh->indices);
  skin_.index_count = static_cast<GLsizei>(mesh->indices.size());
  glBindVertexArray(0);
  glGenBuffers(1, &skin_.matrices);
  glBindBuffer(GL_TEXTURE_BUFFER, skin_.matrices);
  glBufferData(GL_TEXTURE_BUFFER, mesh->inverse_binds.size() * sizeof(Eigen::Matrix4f), nullptr,
               GL_STREAM_DRAW);
  glGenTextures(1, &skin_.texture);
  glBindTexture(GL_TEXTURE_BUFFER, skin_.texture);
  glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, skin_.matrices);
  glBindTexture(GL_TEXTURE_BUFFER, 0);
  joint_matrices_.resize(mesh->inverse_binds.size());
  uploaded_mesh_ = mesh;
}

bool Renderer::upload_skinning(const FigureDrawing& figure) {
  const std::shared_ptr<const SkinnedMesh>& mesh = figure.mesh;
  if (!mesh || figure.world.size() != mesh->inverse_binds.size()) return false;
  if (mesh != uploaded_mesh_) upload_mesh(mesh);
  for (size_t j = 0; j < figure.world.size(); ++j)
    joint_matrices_[j] = figure.world[j].matrix() * mesh->inverse_binds[j];
  glBindBuffer(GL_TEXTURE_BUFFER, skin_.matrices);
  glBufferSubData(GL_TEXTURE_BUFFER, 0, joint_matrices_.size() * sizeof(Eigen::Matrix4f),
                  joint_matrices_.data());
  return true;
}

void Renderer::draw_mesh(const Eigen::Matrix4f& view_projection, const Program& program) {
  glUseProgram(program.id);
  glUniformMatrix4fv(program.view_projection, 1, GL_FALSE, view_projection.data());
  glUniform3fv(program.color, 1, kMeshColor.data());
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_BUFFER, skin_.texture);
  glUniform1i(program.joint_matrices, 0);
  glBindVertexArray(skin_.vao);
  glDrawElements(GL_TRIANGLES, skin_.index_count, GL_UNSIGNED_INT, nullptr);
  glBindTexture(GL_TEXTURE_BUFFER, 0);
  ++stats_.draw_calls;
  stats_.triangles += skin_.index_count / 3;
}

void Renderer::add_skeleton(const FigureDrawing& figure, bool feet_only) {
  auto capsule = [&](const Eigen::Vector3f& a, const Eigen::Vector3f& b, float radius,
                     const Eigen::Vector3f& c) {
    instances_.push_back(
        {{a.x(), a.y(), a.z()}, radius, {b.x(), b.y(), b.z()}, {c.x(), c.y(), c.z()}});
  };
  const size_t n = figure.joints.size();
  // A joint on no bone (a static root left behind by its animated child) is not drawn.
  on_bone_.assign(n, false);
  for (size_t j = 0; j < n; ++j)
    if (figure.parents[j] >= 0) on_bone_[j] = on_bone_[figure.parents[j]] = true;
  for (size_t j = 0; j < n; ++j) {
    if (!on_bone_[j]) continue;
    const bool hot = j < figure.highlighted.size() && figure.highlighted[j];
    if (feet_only && !hot) continue;
    const Eigen::Vector3f& p = figure.joints[j];
    capsule(p, p, kBoneRadius * (hot ? 1.8f : 1.25f), hot ? kContactColor : kBoneColor);
    if (feet_only || figure.parents[j] < 0) continue;
    const Eigen::Vector3f& parent = figure.joints[figure.parents[j]];
    if ((p - parent).norm() >= 1e-4f) capsule(parent, p, kBoneRadius, kBoneColor);
  }
}

void Renderer::draw_capsules(const Program& program, const Eigen::Matrix4f& view_projection,
                             bool fine) {
  if (instances_.empty()) return;
  glUseProgram(program.id);
  glUniformMatrix4fv(program.view_projection, 1, GL_FALSE, view_projection.data());
  const GLsizei count = fine ? fine_capsule_index_count_ : coarse_capsule_index_count_;
  const size_t first = fine ? size_t(coarse_capsule_index_count_) * sizeof(uint16_t) : 0;
  glBindVertexArray(capsule_vao_);
  glDrawElementsInstanced(GL_TRIANGLES, count, GL_UNSIGNED_SHORT,
                          reinterpret_cast<const void*>(first),
                          static_cast<GLsizei>(instances_.size()));
  ++stats_.draw_calls;
  stats_.triangles += long(count / 3) * long(instances_.size());
}

void Renderer::queue(const Camera& camera, FigureDrawing figure, int x, int y, int width,
                     int height) {
  queued_camera_ = camera;
  queued_figure_ = std::move(figure);
  queued_at_ = {x, y, std::max(width, 1), std::max(height, 1)};
}

void Renderer::draw_queued() {
  const Rectangle& r = queued_at_;
  glViewport(r.x, r.y, r.width, r.height);
  glEnable(GL_SCISSOR_TEST);  // the clear, too, stays inside the rectangle
  glScissor(r.x, r.y, r.width, r.height);
  glClearColor(kBackground[0], kBackground[1], kBackground[2], 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  const Camera& camera = queued_camera_;
  const FigureDrawing& figure = queued_figure_;
  const int width = r.width, height = r.height;
  stats_ = {};
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_BLEND);
  const Eigen::Matrix4f view_projection =
      camera.projection(float(width) / float(std::max(height, 1))) * camera.view();
  const Eigen::Vector3f eye = camera.eye();

  // Opaque figure first, so that the depth test spares the grid's blending behind it.
  for (const Program* p : {&capsule_program_, &mesh_program_}) {
    glUseProgram(p->id);
    glUniform3fv(p->eye, 1, eye.data());
  }
  const bool mesh_drawn = upload_skinning(figure);
  if (mesh_drawn) draw_mesh(view_projection, mesh_program_);
  instances_.clear();
  add_skeleton(figure, mesh_drawn);
  glBindBuffer(GL_ARRAY_BUFFER, instance_buffer_);
  if (instances_.size() > instance_capacity_) {
    instance_capacity_ = instances_.size();
    glBufferData(GL_ARRAY_BUFFER, instance_capacity_ * sizeof(Capsule), nullptr, GL_STREAM_DRAW);
  }
  glBufferSubData(GL_ARRAY_BUFFER, 0, instances_.size() * sizeof(Capsule), instances_.data());
  // The bones' radius in pixels at the camera's target, where the figure is.
  const float bone_pixels =
      kBoneRadius * float(height) / (2 * camera.distance * std::tan(camera.fov_y / 2));
  const bool fine = bone_pixels >= kFineCapsuleFromPixels;
  glEnable(GL_CULL_FACE);
  draw_capsules(capsule_program_, view_projection, fine);
  glDisable(GL_CULL_FACE);

  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glUseProgram(line_program_.id);
  glUniformMatrix4fv(line_program_.view_projection, 1, GL_FALSE, view_projection.data());
  glUniform3fv(line_program_.eye, 1, eye.data());
  glBindVertexArray(lines_vao_);
  glDrawArrays(GL_LINES, 0, line_vertex_count_);
  ++stats_.draw_calls;

  // The shadow over the grid, under the figure (the depth test; no writes).
  glEnable(GL_STENCIL_TEST);
  glClear(GL_STENCIL_BUFFER_BIT);
  glStencilFunc(GL_EQUAL, 0, 0xff);
  glStencilOp(GL_KEEP, GL_KEEP, GL_INCR);
  glDepthMask(GL_FALSE);
  const Eigen::Matrix4f shadow = view_projection * floor_shadow();
  if (mesh_drawn) draw_mesh(shadow, mesh_shadow_program_);
  draw_capsules(capsule_shadow_program_, shadow, fine);
  glDepthMask(GL_TRUE);
  glDisable(GL_STENCIL_TEST);

  glBindVertexArray(0);
  glUseProgram(0);
  glDisable(GL_DEPTH_TEST);
}

}  // namespace penmime::editor
