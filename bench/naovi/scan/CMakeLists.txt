add_executable(naovi_scan_bench scan_bench.cpp)
target_link_libraries(naovi_scan_bench PRIVATE naokit::naovi benchmark::benchmark)
naokit_target(naovi_scan_bench)
# The callgrind driver (instructions per frame and per sample, docs/vision.md).
add_executable(naovi_scan_ipp scan_ipp.cpp)
target_link_libraries(naovi_scan_ipp PRIVATE naokit::naovi)
naokit_target(naovi_scan_ipp)
