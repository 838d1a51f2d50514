add_executable(naovi_camera_bench camera_bench.cpp)
target_link_libraries(naovi_camera_bench PRIVATE naokit::naovi benchmark::benchmark)
target_compile_definitions(naovi_camera_bench PRIVATE NAOKIT_DATA_DIR_DEFAULT="${NAOKIT_DATA_DIR}")
naokit_target(naovi_camera_bench)
