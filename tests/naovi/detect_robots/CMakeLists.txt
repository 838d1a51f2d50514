# Rendered scenes: slow under qemu (x87 emulated in software) and ASan; 900 s per case at most.
naokit_add_gtest(naovi_detect_robots_test TIMEOUT 900
  SOURCES robots_test.cpp robots_log_test.cpp
  LIBS naokit::naovi naokit::opencv_imgproc)
