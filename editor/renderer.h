#pragma once
// Draws the 3D scene (ground grid, skeleton as shaded capsules or the skinned
// mesh) into a rectangle of the window: the viewport panel's, from an ImGui
// draw callback. Knows nothing of ImGui or of the motion set: it is handed
// joint transforms.
//
// Cheap on a software rasteriser (llvmpipe): every buffer but the per-frame
// capsule instances and joint matrices is uploaded once, the skeleton is one
// instanced draw of a capsule tessellated for its size on screen, nothing is allocated per
// frame once the vectors have grown, and there is no multisampling.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "camera.h"
#include "gl.h"
#include "penmime/pipeline/skinned_mesh.h"

namespace penmime::editor {

struct FigureDrawing {
  std::vector<Eigen::Vector3f> joints;  // world positions
  std::vector<int> parents;             // -1 for the root
  std::vector<bool> highlighted;        // joints drawn in the contact colour (planted feet)
  // With a mesh and one world transform per joint, the mesh skinned to them is
  // drawn instead of the capsules (planted feet still show as balls).
  std::vector<Eigen::Affine3f> world;
  std::shared_ptr<const SkinnedMesh> mesh;
};

// What the last draw_queued() drew, for the frame-time report and tests.
struct RenderStats {
  int draw_calls = 0;
  long triangles = 0;
};

class Renderer {
 public:
  Renderer();
  Renderer(const Renderer&) = delete;
  ~Renderer();

  // Keeps a scene for draw_queued(), which draws it into the bound
  // framebuffer's rectangle at (x, y) from its bottom-left corner, in pixels:
  // straight into the window, so a software rasteriser fills it once, not
  // again for an offscreen copy.
  void queue(const Camera& camera, FigureDrawing figure, int x, int y, int width, int height);
  void draw_queued();
  const RenderStats& stats() const { return stats_; }

 private:
  struct Capsule {  // one instance: a segment a..b swept by a ball
    float a[3], radius, b[3], color[3];
  };
  struct Program {
    GLuint id = 0;
    GLint view_projection = -1, eye = -1, color = -1, joint_matrices = -1;
  };
  struct SkinBuffers {
    GLuint vao = 0, vertices = 0, indices = 0, matrices = 0, texture = 0;
    GLsizei index_count = 0;
  };
  struct Rectangle {
    int x = 0, y = 0, width = 0, height = 0;
  };
  void add_skeleton(const FigureDrawing& figure, bool feet_only);
  // The figure's joint matrices into the mesh's texture buffer, once a frame;
  // false when it has no mesh that fits its skeleton.
  bool upload_skinning(const FigureDrawing& figure);
  // The uploaded mesh, with `program` (lit, or the shadow's).
  void draw_mesh(const Eigen::Matrix4f& view_projection, const Program& program);
  // The instances_ added, with `program` (lit, or the shadow's).
  void draw_capsules(const Program& program, const Eigen::Matrix4f& view_projection, bool fine);
  void upload_mesh(const std::shared_ptr<const SkinnedMesh>& mesh);
  void release_mesh();

  Program capsule_program_, mesh_program_, line_program_;
  Program capsule_shadow_program_, mesh_shadow_program_;
  GLuint capsule_vao_ = 0, capsule_vertices_ = 0, capsule_indices_ = 0, instance_buffer_ = 0;
  GLsizei coarse_capsule_index_count_ = 0, fine_capsule_index_count_ = 0;  // coarse first
  size_t instance_capacity_ = 0;
  GLuint lines_vao_ = 0, lines_buffer_ = 0;
  GLsizei line_vertex_count_ = 0;
  SkinBuffers skin_;
  std::shared_ptr<const SkinnedMesh> uploaded_mesh_;  // held, so that its address stays unique
  // Per-frame scratch, kept to reuse its memory.
  std::vector<Capsule> instances_;
  std::vector<bool> on_bone_;
  std::vector<Eigen::Matrix4f> joint_matrices_;
  RenderStats stats_;
  Camera queued_camera_;
  FigureDrawing queued_figure_;
  Rectangle queued_at_;
};

}  // namespace penmime::editor
