naokit_add_gtest(naovi_camera_tests
  SOURCES bhuman_log_test.cpp replay_test.cpp convert_test.cpp v4l2_test.cpp v4l2_userptr_test.cpp fake_v4l2.cpp test_util.cpp
  LIBS naokit::naovi JPEG::JPEG PNG::PNG)
