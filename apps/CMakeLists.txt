# The thin drivers. `reefsph` is the scene runner.
add_custom_target(reefsph_version_file
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/version.cpp
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
  COMMENT "Recording the code version")

add_library(reefsph_app STATIC
  estimate.cpp
  fault_injection.cpp
  record_files.cpp
  resume.cpp
  run_driver.cpp
  run_outputs.cpp
  scene_report.cpp
  stop_signals.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
)
add_dependencies(reefsph_app reefsph_version_file)
target_include_directories(reefsph_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(reefsph_app PUBLIC reefsph::core reefsph::parallel nlohmann_json::nlohmann_json
                                  PRIVATE reefsph_warnings)

add_executable(reefsph reefsph.cpp)
target_link_libraries(reefsph PRIVATE reefsph_app CLI11::CLI11 reefsph_warnings)
target_compile_definitions(reefsph PRIVATE REEFSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# docs/scenes.md is generated from docs/scenes.md.in and the key tables;
# `cmake --build --preset release --target scene-reference` rewrites it, and
# the test SceneReference.IsCurrent fails when it is stale.
add_executable(reefsph-scene-reference scene_reference.cpp)
target_link_libraries(reefsph-scene-reference PRIVATE reefsph::core reefsph_warnings)
add_custom_target(scene-reference
  COMMAND reefsph-scene-reference ${PROJECT_SOURCE_DIR}/docs/scenes.md.in ${PROJECT_SOURCE_DIR}/docs/scenes.md
  COMMENT "Writing docs/scenes.md")
