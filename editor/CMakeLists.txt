# penmime-editor (DESIGN §9). The document and its undoable edits are a
# library of their own, so tests drive them without a window.
add_library(penmime_editor_core STATIC table_rows.cpp document.cpp actions.cpp)
target_include_directories(penmime_editor_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(penmime_editor_core PUBLIC penmime_pipeline)

add_executable(penmime-editor
  main.cpp
  editor_app.cpp
  gl.cpp
  editor_state.cpp
  camera.cpp
  renderer.cpp
  screenshot.cpp
  panel_clips.cpp
  panel_timeline.cpp
  panel_examples.cpp
  panel_parameter_space.cpp
  panel_viewport.cpp
)
# GL 3.3 core entry points come straight from libGL (GL_GLEXT_PROTOTYPES, see gl.h).
target_link_libraries(penmime-editor PRIVATE
  penmime_editor_core PkgConfig::imgui glfw OpenGL::GL PkgConfig::stb CLI11::CLI11 ${CMAKE_DL_LIBS})
install(TARGETS penmime-editor RUNTIME DESTINATION bin)
