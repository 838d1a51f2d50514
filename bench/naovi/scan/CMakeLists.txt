add_executable(naovi_scan_bench scan_bench.cpp)
target_link_libraries(naovi_scan_bench PRIVATE naokit::naovi benchmark::benchmark)
naokit_target(naovi_scan_bench)
