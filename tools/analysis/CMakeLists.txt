# Analysis programs behind figures in the docs: built (so they keep compiling) but not installed.
if(NOT NAOKIT_HOST_TOOLS)
  return()
endif()
# docs/calibration.md: where the calibrated LUT and B-Human's table disagree on orange.
add_executable(naovi_orange_misses orange_misses.cpp)
target_link_libraries(naovi_orange_misses PRIVATE naokit::naovi naokit::opencv_core)
naokit_target(naovi_orange_misses)
