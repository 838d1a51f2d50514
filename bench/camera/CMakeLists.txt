# What the camera module pays per frame to put a frame the V4L2 driver delivered on the blackboard: the
# zero-copy path (USERPTR: the driver wrote into a reserved blackboard buffer; the module writes the
# header and publishes) against the baseline in the same program, the MMAP path's one copy into a free
# buffer. Not run by ctest except a smoke run.
add_executable(camera_publish_bench camera_publish_bench.cpp)
target_link_libraries(camera_publish_bench PRIVATE naokit_modules_common naokit::core benchmark::benchmark)
naokit_target(camera_publish_bench)
if(NAOKIT_BUILD_TESTS)
  add_test(NAME modules.camera_publish_bench_smoke COMMAND camera_publish_bench --benchmark_min_time=0.002)
  set_tests_properties(modules.camera_publish_bench_smoke PROPERTIES TIMEOUT 120)
endif()
