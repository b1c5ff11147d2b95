# Google Benchmark programs. A tiny run of each is registered with CTest as a
# smoke test (label "bench"); timings live in perf/, never in tests.
add_executable(bench_core bench_core.cpp)
target_link_libraries(bench_core PRIVATE reefsph::core benchmark::benchmark reefsph_warnings)
if(REEFSPH_BUILD_TESTS)
  add_test(NAME bench_core_smoke
           COMMAND bench_core --benchmark_min_time=0.01 --benchmark_filter=/4096|/16384/1|Kernel)
  set_tests_properties(bench_core_smoke PROPERTIES LABELS bench TIMEOUT 120)
endif()
