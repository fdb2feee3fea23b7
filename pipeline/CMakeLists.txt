# The offline pipeline: importers, analysis, database, export; and the `penmime` command.
add_library(penmime_pipeline
  src/import_error.cpp
  src/error_line.cpp
  src/json_input.cpp
  src/content_hash.cpp
  src/file_write.cpp
  src/bvh_reader.cpp
  src/bvh_writer.cpp
  src/gltf_accessors.cpp
  src/gltf_animation.cpp
  src/gltf_draco.cpp
  src/gltf_reader.cpp
  src/gltf_skeleton.cpp
  src/gltf_skinning.cpp
  src/gltf_external_files.cpp
  src/gltf_json_checks.cpp
  src/joint_naming.cpp
  src/joint_roles.cpp
  src/retarget.cpp
  src/world_frame.cpp
  src/import.cpp
  src/root_motion.cpp
  src/figure_recording.cpp
  src/leg_joints.cpp
  src/body_root.cpp
  src/in_place_travel.cpp
  src/foot_contacts.cpp
  src/keyframes.cpp
  src/segmentation.cpp
  src/example_parameters.cpp
  src/blend_basis_fit.cpp
  src/leave_one_out.cpp
  src/motion_metrics.cpp src/motion_metrics_run.cpp src/motion_metrics_sweep.cpp src/motion_metrics_tracking.cpp
  src/gesture_families.cpp src/gesture_checks.cpp
  src/package_writer.cpp
  src/sqlite.cpp
  src/motion_set_db.cpp
  src/skinned_mesh.cpp
  src/set_edits.cpp
  src/set_history.cpp
  src/set_tables.cpp
  src/set_working_copy.cpp
  src/set_assembly.cpp
  src/set_integrity.cpp
  src/set_validation.cpp
  src/example_checks.cpp
  src/recipe.cpp
  src/set_output.cpp
  src/set_borrow.cpp
  src/studio_set.cpp
  src/gltf_writer.cpp
  src/studio_rig.cpp src/studio_animation.cpp src/studio_gait.cpp src/studio_in_place.cpp src/studio_motions.cpp
)
# The documented schema is the one executed: embed sql/schema.sql as kSchemaSql
# and each later version's migration (sql/migration_*.sql) beside it.
file(READ sql/schema.sql PENMIME_SCHEMA_SQL)
file(READ sql/migration_2_mesh.sql PENMIME_MIGRATION_2_SQL)
file(READ sql/migration_3_borrowed.sql PENMIME_MIGRATION_3_SQL)
file(READ sql/migration_4_history.sql PENMIME_MIGRATION_4_SQL)
file(READ ${PROJECT_SOURCE_DIR}/motionsets/studio/recipe.json PENMIME_STUDIO_RECIPE)
configure_file(sql/schema_sql.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/schema_sql.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS sql/schema.sql sql/migration_2_mesh.sql
  sql/migration_3_borrowed.sql sql/migration_4_history.sql ${PROJECT_SOURCE_DIR}/motionsets/studio/recipe.json)
target_include_directories(penmime_pipeline PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(penmime_pipeline PRIVATE PENMIME_VERSION="${PROJECT_VERSION}")
target_include_directories(penmime_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(penmime_pipeline
  PUBLIC penmime_runtime
  PRIVATE TinyGLTF::TinyGLTF draco::draco nlohmann_json::nlohmann_json PkgConfig::stb
  SQLite::SQLite3)

add_executable(penmime
  cli/main.cpp
  cli/import_options.cpp
  cli/inspect_command.cpp
  cli/fk_command.cpp
  cli/set_command.cpp
  cli/export_command.cpp
  cli/build_command.cpp
  cli/synth_command.cpp
  cli/progress_bar.cpp
  cli/run_command.cpp
  cli/runtime_inputs.cpp
  cli/tablet_command.cpp
  cli/metrics_command.cpp
  cli/gestures_command.cpp
  cli/metrics_report.cpp
  cli/retarget_command.cpp
)
target_link_libraries(penmime PRIVATE penmime_pipeline CLI11::CLI11 nlohmann_json::nlohmann_json)
if(PENMIME_TABLET)
  target_link_libraries(penmime PRIVATE penmime_tablet)
  target_compile_definitions(penmime PRIVATE PENMIME_HAS_TABLET)
endif()
install(TARGETS penmime RUNTIME DESTINATION bin)
