# Colour classification, LUT files, B-Human import, calibration, YUV conversions. Robot side: these
# use only naovi and OpenCV core/imgproc, so they run natively, sanitized and under qemu.
naokit_add_gtest(naovi_color_tests
  SOURCES lut_test.cpp lut_io_test.cpp bhuman_test.cpp yuv_hsl_test.cpp
  LIBS naokit::naovi naokit::opencv_imgproc)
# Real-data checks (all 160 B-Human 2009 frames) and calibration timing, in their own program so
# that they can be run alone (ctest -R naovi_color_data).
naokit_add_gtest(naovi_color_data_tests
  SOURCES calibrate_test.cpp
  LIBS naokit::naovi naokit::opencv_core
  TIMEOUT 900)
