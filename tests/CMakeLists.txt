# GoogleTest suite, registered with CTest. Unit tests run in seconds; the
# physics regressions (hydrostatic tank, dam break) take a minute or two each
# in the release build.
include(GoogleTest)

add_library(reefsph_testing INTERFACE)
target_link_libraries(reefsph_testing INTERFACE reefsph::core GTest::gtest GTest::gtest_main reefsph_warnings)
target_compile_definitions(reefsph_testing INTERFACE
  REEFSPH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  REEFSPH_BINARY="$<TARGET_FILE:reefsph>")

function(reefsph_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE reefsph_testing)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

reefsph_test(test_kernels)
reefsph_test(test_cell_list)
reefsph_test(test_pair_terms)
reefsph_test(test_config)
reefsph_test(test_waves)
reefsph_test(test_gauges)
reefsph_test(test_simulation)
reefsph_test(test_cli)
add_dependencies(test_cli reefsph)
reefsph_test(test_hydrostatic)
reefsph_test(test_dam_break)
reefsph_test(test_lattice)
reefsph_test(test_reef_tank)

# The flat-bed flume, run once per scheme through the command line (CTest
# fixtures, a few minutes each); test_flat_flume reads their waves.json.
set(FLUME_RUNS "${CMAKE_CURRENT_BINARY_DIR}/flat-flume")
foreach(scheme improved conventional)
  add_test(NAME flat_flume_${scheme}
           COMMAND reefsph run "${CMAKE_CURRENT_SOURCE_DIR}/scenes/flat-flume.toml"
                   --set scheme.name=${scheme} --out "${FLUME_RUNS}/${scheme}" --quiet)
  set_tests_properties(flat_flume_${scheme} PROPERTIES FIXTURES_SETUP flat_flume TIMEOUT 900)
endforeach()
add_executable(test_flat_flume test_flat_flume.cpp)
target_link_libraries(test_flat_flume PRIVATE reefsph_testing nlohmann_json::nlohmann_json)
target_compile_definitions(test_flat_flume PRIVATE REEFSPH_FLUME_RUNS="${FLUME_RUNS}")
gtest_discover_tests(test_flat_flume DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60 FIXTURES_REQUIRED flat_flume)
