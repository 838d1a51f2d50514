naokit_add_gtest(naovi_render_test
  SOURCES render_test.cpp
  LIBS naokit::naovi)
