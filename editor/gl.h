#pragma once
// OpenGL 3.3 core. Linux's libGL exports every core entry point, so they are
// declared directly (GL_GLEXT_PROTOTYPES) rather than through a loader.

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

namespace penmime::editor {

// A linked program from GLSL 330 sources; throws std::runtime_error with the compiler's log.
GLuint link_program(const char* vertex_source, const char* fragment_source);

}  // namespace penmime::editor
