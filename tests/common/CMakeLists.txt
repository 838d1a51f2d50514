naokit_add_gtest(common_tests SOURCES value_test.cpp joints_test.cpp yuv_test.cpp image_test.cpp
  LIBS naokit::core naokit::naomo naokit::naovi)
