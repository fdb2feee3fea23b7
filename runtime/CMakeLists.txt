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
  src/name_rules.cpp
  src/timewarp.cpp
  src/blend_tracks.cpp
  src/pose_blend.cpp
  src/root_correction.cpp
  src/leg_ik.cpp
  src/foot_constraints.cpp
  src/posture_layer.cpp
  src/motion_engine.cpp
  src/transitions.cpp
  src/input_file.cpp
  src/pen_trace.cpp
  src/intent_filter.cpp
  src/pen_interface.cpp
  src/pen_path.cpp
  src/pen_target_steering.cpp
  src/figure.cpp
  src/c_api.cpp
)
add_library(penmime::runtime ALIAS penmime_runtime)
target_include_directories(penmime_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(penmime_runtime PUBLIC Eigen3::Eigen)
# A static C++ library linked by a C program's linker needs the C++ runtime
# named (operator new, exceptions), and libm for every linker (atan2f).
target_link_libraries(penmime_runtime INTERFACE $<$<NOT:$<LINK_LANGUAGE:CXX>>:stdc++> m)
set_target_properties(penmime_runtime PROPERTIES POSITION_INDEPENDENT_CODE ON)
set_target_properties(penmime_runtime PROPERTIES EXPORT_NAME runtime OUTPUT_NAME penmime)

# Installed: the library, its headers, a CMake package (find_package(penmime)
# gives penmime::runtime) and a pkg-config file.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS penmime_runtime EXPORT penmimeTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(penmime_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/penmime)
install(EXPORT penmimeTargets NAMESPACE penmime:: DESTINATION ${penmime_cmake_dir})
configure_package_config_file(penmimeConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/penmimeConfig.cmake
                              INSTALL_DESTINATION ${penmime_cmake_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/penmimeConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/penmimeConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/penmimeConfigVersion.cmake
        DESTINATION ${penmime_cmake_dir})
# The .pc names its prefix relative to itself, so the tree it is installed
# in works wherever `cmake --install --prefix` put it.
file(RELATIVE_PATH penmime_pc_to_prefix "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
configure_file(penmime.pc.in ${CMAKE_CURRENT_BINARY_DIR}/penmime.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/penmime.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
