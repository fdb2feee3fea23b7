# Tests: GoogleTest through CTest; benchmarks: Google Benchmark (never timed tests).
set(PENMIME_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder of the shared real test data (mocap, glTF, HID descriptors)")
set(PENMIME_FIXTURES "${CMAKE_CURRENT_SOURCE_DIR}/fixtures")

include(GoogleTest)

# One test binary per area; each gets the data folders as compile definitions.
function(penmime_test name)
  add_executable(${name} ${ARGN} unit/test_support.cpp)
  target_link_libraries(${name} PRIVATE penmime_pipeline nlohmann_json::nlohmann_json GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    PENMIME_SHARED_DATA="${PENMIME_SHARED_DATA}"
    PENMIME_FIXTURES="${PENMIME_FIXTURES}"
    PENMIME_RECIPES="${CMAKE_CURRENT_SOURCE_DIR}/recipes"
    PENMIME_CLI="$<TARGET_FILE:penmime>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

penmime_test(runtime_core_test unit/forward_kinematics_test.cpp)
penmime_test(bvh_test unit/bvh_reader_test.cpp unit/bvh_writer_test.cpp)
penmime_test(import_test unit/shared_data_import_test.cpp unit/world_frame_test.cpp)
penmime_test(gltf_test unit/gltf_reader_test.cpp)
penmime_test(cli_test unit/cli_test.cpp unit/bad_input_test.cpp)
penmime_test(package_test unit/package_test.cpp)
penmime_test(analysis_test unit/analysis_test.cpp)
penmime_test(motion_set_db_test unit/motion_set_db_test.cpp unit/durability_test.cpp)
target_link_libraries(motion_set_db_test PRIVATE SQLite::SQLite3)

add_subdirectory(tools)
add_subdirectory(bench)
