# penmime-editor (DESIGN §9). The document and its undoable edits, and the
# pen emulation and preview, are a library of their own, so tests drive them
# without a window.
add_library(penmime_editor_core STATIC
  document.cpp actions.cpp import_job.cpp directory_listing.cpp
  pen_emulation.cpp pen_preview.cpp input_script.cpp)
target_include_directories(penmime_editor_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(penmime_editor_core PUBLIC penmime_pipeline PRIVATE nlohmann_json::nlohmann_json)
# GLFW's key codes (a header) name the keys of input scripts.
target_include_directories(penmime_editor_core PRIVATE $<TARGET_PROPERTY:glfw,INTERFACE_INCLUDE_DIRECTORIES>)

add_executable(penmime-editor
  main.cpp
  editor_app.cpp
  gl.cpp
  editor_state.cpp
  camera.cpp
  renderer.cpp
  screenshot.cpp
  panel_layout.cpp
  panel_clips.cpp
  panel_timeline.cpp
  panel_examples.cpp
  panel_parameter_space.cpp
  coverage_shading.cpp
  history_plot.cpp
  panel_viewport.cpp
  file_browser.cpp
  panel_export.cpp
  save_as_dialog.cpp
  panel_pen.cpp
  performance_track.cpp
  pen_gizmos.cpp
  pen_input.cpp
  tablet_source.cpp
  widget_map.cpp
  input_player.cpp
  state_report.cpp
  elided_text.cpp
)
# GL 3.3 core entry points come straight from libGL (GL_GLEXT_PROTOTYPES, see gl.h).
target_link_libraries(penmime-editor PRIVATE
  penmime_editor_core PkgConfig::imgui glfw OpenGL::GL PkgConfig::stb CLI11::CLI11
  nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
# The pen preview reads live tablets when the build has them.
if(PENMIME_TABLET)
  target_link_libraries(penmime-editor PRIVATE penmime_tablet)
  target_compile_definitions(penmime-editor PRIVATE PENMIME_HAS_TABLET)
endif()
install(TARGETS penmime-editor RUNTIME DESTINATION bin)
