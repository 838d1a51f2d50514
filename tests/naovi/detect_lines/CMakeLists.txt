# Rendered scenes: slow under qemu (x87 emulated in software) and ASan; 900 s per case at most.
naokit_add_gtest(naovi_detect_lines_test TIMEOUT 900
  SOURCES lines_test.cpp
  LIBS naokit::naovi naokit::opencv_imgproc)
