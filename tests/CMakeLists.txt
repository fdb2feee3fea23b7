# Tests: GoogleTest through CTest; benchmarks: Google Benchmark (never timed tests).
set(PENMIME_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder of the shared real test data (mocap, glTF, HID descriptors)")
set(PENMIME_FIXTURES "${CMAKE_CURRENT_SOURCE_DIR}/fixtures")

include(GoogleTest)

# One test binary per area; each gets the data folders as compile definitions.
# unit/ tests call the libraries (some also check one command's answer to one
# input); integration/ tests run whole commands and chains end to end (CLI,
# scenarios, metrics, durability under kills, failures of the disk and the
# file system); support/ is what both share.
function(penmime_test name)
  add_executable(${name} ${ARGN} support/test_support.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(${name} PRIVATE penmime_pipeline nlohmann_json::nlohmann_json GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    PENMIME_SHARED_DATA="${PENMIME_SHARED_DATA}"
    PENMIME_FIXTURES="${PENMIME_FIXTURES}"
    PENMIME_RECIPES="${CMAKE_CURRENT_SOURCE_DIR}/recipes"
    PENMIME_CLI="$<TARGET_FILE:penmime>"
    PENMIME_ON_X_SERVER="${CMAKE_CURRENT_SOURCE_DIR}/tools/on_x_server.sh")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

penmime_test(runtime_core_test unit/forward_kinematics_test.cpp unit/leg_ik_test.cpp)
penmime_test(bvh_test unit/bvh_reader_test.cpp unit/bvh_writer_test.cpp)
penmime_test(import_test unit/shared_data_import_test.cpp unit/world_frame_test.cpp)
penmime_test(gltf_test unit/gltf_reader_test.cpp unit/gltf_file_access_test.cpp)
penmime_test(cli_test integration/cli_test.cpp integration/bad_input_test.cpp
  integration/output_paths_test.cpp)
target_compile_definitions(cli_test PRIVATE
  PENMIME_STUDIO_PACKAGE="${CMAKE_BINARY_DIR}/motionsets/studio.pmpkg"
  PENMIME_STUDIO_SET="${CMAKE_BINARY_DIR}/motionsets/studio.pmset.sqlite"
  PENMIME_TRACES="${CMAKE_CURRENT_SOURCE_DIR}/traces")
add_dependencies(cli_test studio_motion_set)
penmime_test(package_test unit/package_test.cpp)
penmime_test(analysis_test unit/analysis_test.cpp unit/in_place_travel_test.cpp)
penmime_test(motion_set_db_test unit/motion_set_db_test.cpp)
target_link_libraries(motion_set_db_test PRIVATE SQLite::SQLite3)
penmime_test(set_history_test unit/set_history_test.cpp)
target_compile_definitions(set_history_test PRIVATE
  PENMIME_STUDIO_SET="${CMAKE_BINARY_DIR}/motionsets/studio.pmset.sqlite"
  PENMIME_STUDIO_CLIPS="${CMAKE_BINARY_DIR}/motionsets/studio-clips")
add_dependencies(set_history_test studio_motion_set)
penmime_test(set_working_copy_test unit/set_working_copy_test.cpp)
target_compile_definitions(set_working_copy_test PRIVATE
  PENMIME_STUDIO_SET="${CMAKE_BINARY_DIR}/motionsets/studio.pmset.sqlite")
add_dependencies(set_working_copy_test studio_motion_set)
penmime_test(durability_test integration/durability_test.cpp)
target_link_libraries(durability_test PRIVATE SQLite::SQLite3)
penmime_test(pen_interface_test unit/pen_interface_test.cpp)
penmime_test(motion_engine_test unit/motion_engine_test.cpp unit/allocation_counter.cpp)
penmime_test(studio_test unit/studio_test.cpp)
penmime_test(retarget_test unit/retarget_test.cpp)
penmime_test(scenario_test integration/scenario_test.cpp)
target_compile_definitions(scenario_test PRIVATE
  PENMIME_STUDIO_PACKAGE="${CMAKE_BINARY_DIR}/motionsets/studio.pmpkg"
  PENMIME_TRACES="${CMAKE_CURRENT_SOURCE_DIR}/traces")
add_dependencies(scenario_test studio_motion_set)
penmime_test(metrics_test integration/metrics_test.cpp)
target_compile_definitions(metrics_test PRIVATE
  PENMIME_STUDIO_PACKAGE="${CMAKE_BINARY_DIR}/motionsets/studio.pmpkg"
  PENMIME_TRACES="${CMAKE_CURRENT_SOURCE_DIR}/traces")
add_dependencies(metrics_test studio_motion_set)
penmime_test(gesture_test unit/gesture_test.cpp)
target_compile_definitions(gesture_test PRIVATE
  PENMIME_STUDIO_PACKAGE="${CMAKE_BINARY_DIR}/motionsets/studio.pmpkg")
add_dependencies(gesture_test studio_motion_set)
penmime_test(c_api_test unit/c_api_test.cpp)
target_compile_definitions(c_api_test PRIVATE
  PENMIME_STUDIO_PACKAGE="${CMAKE_BINARY_DIR}/motionsets/studio.pmpkg")
add_dependencies(c_api_test studio_motion_set)
penmime_test(intent_filter_test unit/intent_filter_test.cpp)
target_compile_definitions(intent_filter_test PRIVATE
  PENMIME_STUDIO_PACKAGE="${CMAKE_BINARY_DIR}/motionsets/studio.pmpkg")
add_dependencies(intent_filter_test studio_motion_set)
penmime_test(absolute_mode_test unit/absolute_mode_test.cpp)
target_compile_definitions(absolute_mode_test PRIVATE
  PENMIME_STUDIO_PACKAGE="${CMAKE_BINARY_DIR}/motionsets/studio.pmpkg"
  PENMIME_TRACES="${CMAKE_CURRENT_SOURCE_DIR}/traces")
add_dependencies(absolute_mode_test studio_motion_set)
penmime_test(failure_test integration/failure_test.cpp)
target_link_libraries(failure_test PRIVATE SQLite::SQLite3)
target_compile_definitions(failure_test PRIVATE
  PENMIME_STUDIO_PACKAGE="${CMAKE_BINARY_DIR}/motionsets/studio.pmpkg"
  PENMIME_STUDIO_SET="${CMAKE_BINARY_DIR}/motionsets/studio.pmset.sqlite"
  PENMIME_STUDIO_CLIPS="${CMAKE_BINARY_DIR}/motionsets/studio-clips")
add_dependencies(failure_test studio_motion_set)
penmime_test(hostile_input_test unit/hostile_input_test.cpp unit/hostile_set_test.cpp
  unit/hostile_arguments_test.cpp)
target_link_libraries(hostile_input_test PRIVATE SQLite::SQLite3)
target_compile_definitions(hostile_input_test PRIVATE
  PENMIME_STUDIO_SET="${CMAKE_BINARY_DIR}/motionsets/studio.pmset.sqlite"
  PENMIME_STUDIO_PACKAGE="${CMAKE_BINARY_DIR}/motionsets/studio.pmpkg"
  PENMIME_TRACES="${CMAKE_CURRENT_SOURCE_DIR}/traces")
add_dependencies(hostile_input_test studio_motion_set)
penmime_test(robustness_test unit/robustness_test.cpp)
target_compile_definitions(robustness_test PRIVATE
  PENMIME_STUDIO_PACKAGE="${CMAKE_BINARY_DIR}/motionsets/studio.pmpkg")
add_dependencies(robustness_test studio_motion_set)
if(PENMIME_TABLET)
  penmime_test(hid_test unit/hid_descriptor_test.cpp unit/hid_backend_test.cpp unit/hid_cli_test.cpp)
  target_link_libraries(hid_test PRIVATE penmime_tablet)
endif()

add_subdirectory(tools)
add_subdirectory(bench)
if(PENMIME_EDITOR)
  penmime_test(editor_actions_test unit/editor_actions_test.cpp)
  target_link_libraries(editor_actions_test PRIVATE penmime_editor_core)
  penmime_test(pen_emulation_test unit/pen_emulation_test.cpp)
  target_link_libraries(pen_emulation_test PRIVATE penmime_editor_core)
  target_compile_definitions(pen_emulation_test PRIVATE
    PENMIME_STUDIO_PACKAGE="${CMAKE_BINARY_DIR}/motionsets/studio.pmpkg"
    PENMIME_STUDIO_SET="${CMAKE_BINARY_DIR}/motionsets/studio.pmset.sqlite")
  penmime_test(editor_import_test unit/editor_import_test.cpp)
  target_link_libraries(editor_import_test PRIVATE penmime_editor_core)
  penmime_test(editor_screenshot_test unit/editor_screenshot_test.cpp unit/editor_screenshots.cpp)
  target_link_libraries(editor_screenshot_test PRIVATE PkgConfig::stb SQLite::SQLite3)
  target_compile_definitions(editor_screenshot_test PRIVATE PENMIME_EDITOR_BIN="$<TARGET_FILE:penmime-editor>"
    PENMIME_STUDIO_SET="${CMAKE_BINARY_DIR}/motionsets/studio.pmset.sqlite"
    PENMIME_TRACES="${CMAKE_CURRENT_SOURCE_DIR}/traces")
  add_dependencies(editor_screenshot_test penmime-editor)
  penmime_test(editor_render_test unit/editor_render_test.cpp unit/editor_screenshots.cpp)
  target_link_libraries(editor_render_test PRIVATE PkgConfig::stb SQLite::SQLite3)
  target_compile_definitions(editor_render_test PRIVATE PENMIME_EDITOR_BIN="$<TARGET_FILE:penmime-editor>"
    PENMIME_MOTIONSETS="${PROJECT_SOURCE_DIR}/motionsets")
  add_dependencies(editor_render_test penmime-editor)
  penmime_test(input_script_test unit/input_script_test.cpp)
  target_link_libraries(input_script_test PRIVATE penmime_editor_core glfw)
  penmime_test(editor_click_test unit/editor_click_test.cpp)
  target_compile_definitions(editor_click_test PRIVATE PENMIME_EDITOR_BIN="$<TARGET_FILE:penmime-editor>"
    PENMIME_STUDIO_SET="${CMAKE_BINARY_DIR}/motionsets/studio.pmset.sqlite")
  add_dependencies(editor_click_test penmime-editor studio_motion_set)
  penmime_test(editor_click_forms_test unit/editor_click_forms_test.cpp)
  target_compile_definitions(editor_click_forms_test PRIVATE PENMIME_EDITOR_BIN="$<TARGET_FILE:penmime-editor>"
    PENMIME_STUDIO_SET="${CMAKE_BINARY_DIR}/motionsets/studio.pmset.sqlite"
    PENMIME_STUDIO_CLIPS="${CMAKE_BINARY_DIR}/motionsets/studio-clips")
  add_dependencies(editor_click_forms_test penmime-editor studio_motion_set)
  penmime_test(editor_click_track_test unit/editor_click_track_test.cpp)
  target_compile_definitions(editor_click_track_test PRIVATE PENMIME_EDITOR_BIN="$<TARGET_FILE:penmime-editor>"
    PENMIME_STUDIO_SET="${CMAKE_BINARY_DIR}/motionsets/studio.pmset.sqlite")
  add_dependencies(editor_click_track_test penmime-editor studio_motion_set)
  penmime_test(editor_click_history_test unit/editor_click_history_test.cpp)
  target_compile_definitions(editor_click_history_test PRIVATE PENMIME_EDITOR_BIN="$<TARGET_FILE:penmime-editor>"
    PENMIME_STUDIO_SET="${CMAKE_BINARY_DIR}/motionsets/studio.pmset.sqlite")
  add_dependencies(editor_click_history_test penmime-editor studio_motion_set penmime)
  penmime_test(panel_layout_test unit/panel_layout_test.cpp ${PROJECT_SOURCE_DIR}/editor/panel_layout.cpp)
  target_include_directories(panel_layout_test PRIVATE ${PROJECT_SOURCE_DIR}/editor)
  target_link_libraries(panel_layout_test PRIVATE PkgConfig::imgui)
endif()
