# Google Benchmark programs. A tiny run of each is registered with CTest as a
# smoke test (label "bench"); timings live in perf/, never in tests.
add_executable(bench_core bench_core.cpp)
target_link_libraries(bench_core PRIVATE reefsph::core benchmark::benchmark reefsph_warnings)
add_executable(bench_step bench_step.cpp)
target_link_libraries(bench_step PRIVATE reefsph::core benchmark::benchmark reefsph_warnings)
if(REEFSPH_BUILD_TESTS)
  # Every scheme's whole step at the smallest size, and the machine limits.
  add_test(NAME bench_step_smoke
           COMMAND bench_step --benchmark_min_time=0.01 "--benchmark_filter=n:10000/|PeakFlops|Triad/n:16777216/threads:1")
  set_tests_properties(bench_step_smoke PROPERTIES LABELS bench TIMEOUT 300)
  add_test(NAME bench_core_smoke
           COMMAND bench_core --benchmark_min_time=0.01 "--benchmark_filter=/4096$|/10000/|Kernel")
  set_tests_properties(bench_core_smoke PROPERTIES LABELS bench TIMEOUT 120)
endif()
