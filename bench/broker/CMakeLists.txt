# Motion-thread wake-up jitter (a plain program, see jitter_bench.cpp). Not run by ctest except for a
# one-second smoke run that checks the program works.
add_executable(broker_jitter_bench jitter_bench.cpp)
target_link_libraries(broker_jitter_bench PRIVATE naokit::core Threads::Threads)
naokit_target(broker_jitter_bench)
if(NAOKIT_BUILD_TESTS)
  add_test(NAME broker.jitter_bench_smoke COMMAND broker_jitter_bench --seconds 1 --baseline-seconds 0.5)
  set_tests_properties(broker.jitter_bench_smoke PROPERTIES TIMEOUT 60)
endif()
