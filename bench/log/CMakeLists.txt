# Log benchmarks: replay of QVGA frames from a naokit log in the page cache (baseline: pread of the same
# bytes from a raw file) and the recorder's cost per frame (baseline: one memcpy of the frame). Not run
# by ctest except for a short smoke run.
add_executable(log_bench log_bench.cpp)
target_link_libraries(log_bench PRIVATE naokit::core benchmark::benchmark)
naokit_target(log_bench)
if(NAOKIT_BUILD_TESTS)
  add_test(NAME log.bench_smoke COMMAND log_bench --benchmark_min_time=0.002)
  set_tests_properties(log.bench_smoke PROPERTIES TIMEOUT 120)
endif()
