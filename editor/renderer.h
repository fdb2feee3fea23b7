#pragma once
// Draws the 3D scene (ground grid, skeleton as shaded capsules) into an
// offscreen colour texture that the viewport panel shows. Knows nothing of
// ImGui or of the motion set: it is handed joint positions.

#include <Eigen/Core>
#include <vector>

#include "camera.h"
#include "gl.h"

namespace penmime::editor {

struct FigureDrawing {
  std::vector<Eigen::Vector3f> joints;  // world positions
  std::vector<int> parents;             // -1 for the root
  std::vector<bool> highlighted;        // joints drawn in the contact colour (planted feet)
};

class Renderer {
 public:
  Renderer();
  Renderer(const Renderer&) = delete;
  ~Renderer();

  // Renders into the offscreen target resized to `width` x `height`; returns its colour texture.
  GLuint render(const Camera& camera, const FigureDrawing& figure, int width, int height);

 private:
  struct Mesh {
    GLuint vao = 0, vbo = 0;
    GLsizei count = 0;
    GLenum mode = GL_TRIANGLES;
  };
  void resize(int width, int height);
  void draw(const Mesh& mesh, const Eigen::Matrix4f& model, const Eigen::Vector3f& color, bool lit);
  void draw_figure(const FigureDrawing& figure);

  GLuint program_ = 0, framebuffer_ = 0, color_ = 0, depth_ = 0;
  int width_ = 0, height_ = 0;
  Mesh sphere_, cylinder_, grid_, axes_;
};

}  // namespace penmime::editor
