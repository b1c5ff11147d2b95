# The scene fuzzer (clang's libFuzzer): configure with the `fuzz` preset,
# which builds everything with -fsanitize=fuzzer-no-link,address,undefined;
# scripts/fuzz.sh builds and runs it.
add_executable(scene_fuzzer scene_fuzzer.cpp)
target_link_libraries(scene_fuzzer PRIVATE reefsph::core)
target_link_options(scene_fuzzer PRIVATE -fsanitize=fuzzer)
