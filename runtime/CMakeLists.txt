# The runtime: Eigen only (DESIGN §1).
add_library(penmime_runtime
  src/skeleton.cpp
  src/pose.cpp
  src/clip.cpp
  src/forward_kinematics.cpp
  src/character_frame.cpp
  src/motion_set.cpp
  src/blend_weights.cpp
  src/package_reader.cpp
)
add_library(penmime::runtime ALIAS penmime_runtime)
target_include_directories(penmime_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(penmime_runtime PUBLIC Eigen3::Eigen)
set_target_properties(penmime_runtime PROPERTIES POSITION_INDEPENDENT_CODE ON)
