# Blackboard benchmark: typed handles and by-name access vs a mutex-guarded std::map (ALMemory's
# design), in one run. Not run by ctest except for a short smoke run that checks the program works.
add_executable(memory_bench memory_bench.cpp)
target_link_libraries(memory_bench PRIVATE naokit::core benchmark::benchmark)
naokit_target(memory_bench)
if(NAOKIT_BUILD_TESTS)
  add_test(NAME memory.bench_smoke COMMAND memory_bench --benchmark_min_time=0.002)
  set_tests_properties(memory.bench_smoke PROPERTIES TIMEOUT 120)
endif()
