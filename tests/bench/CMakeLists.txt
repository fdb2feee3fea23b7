# `penmime-bench`: every benchmark in one Google Benchmark program
# (run with --benchmark_format=json). Built by the default build.
add_executable(penmime-bench import_bench.cpp package_bench.cpp engine_bench.cpp pipeline_bench.cpp)
target_link_libraries(penmime-bench PRIVATE penmime_pipeline benchmark::benchmark_main)
target_compile_definitions(penmime-bench PRIVATE PENMIME_SHARED_DATA="${PENMIME_SHARED_DATA}"
  PENMIME_STUDIO_PACKAGE="${CMAKE_BINARY_DIR}/motionsets/studio.pmpkg"
  PENMIME_STUDIO_RECIPE="${PROJECT_SOURCE_DIR}/motionsets/studio/recipe.json")

# `penmime-update-count`: 600 figure updates, no timing, for callgrind's
# instruction count per update (CONTRIBUTING.md).
add_executable(penmime-update-count update_count.cpp)
target_link_libraries(penmime-update-count PRIVATE penmime_pipeline)
target_compile_definitions(penmime-update-count PRIVATE PENMIME_SHARED_DATA="${PENMIME_SHARED_DATA}")
