# Colour classification benchmarks: the 768-byte LUT against eight cv::inRange calls and against the
# 64^3 table, YUV conversions of a whole frame, recalibration. color_ipp is the program run under
# callgrind for instructions per pixel (docs/lut-format.md, "Performance").
add_executable(naovi_color_bench color_bench.cpp)
target_link_libraries(naovi_color_bench PRIVATE naokit::naovi naokit::opencv_imgproc benchmark::benchmark)
target_compile_definitions(naovi_color_bench PRIVATE NAOKIT_DATA_DIR_DEFAULT="${NAOKIT_DATA_DIR}"
  NAOKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
naokit_target(naovi_color_bench)
add_executable(naovi_color_ipp color_ipp.cpp)
target_link_libraries(naovi_color_ipp PRIVATE naokit::naovi naokit::opencv_imgproc)
target_compile_definitions(naovi_color_ipp PRIVATE NAOKIT_DATA_DIR_DEFAULT="${NAOKIT_DATA_DIR}"
  NAOKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
naokit_target(naovi_color_ipp)
