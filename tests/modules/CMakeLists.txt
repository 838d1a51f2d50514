# Tests of naokit's own modules (modules/): record-then-replay through the broker, the recorder's
# bounded queue, the player's seek and step, the NaoVi module against the library, cut logs.
naokit_add_gtest(modules_tests SOURCES modules_test.cpp
  LIBS naokit::core naokit::naovi naokit::naomo naokit_log_player naokit_recorder TIMEOUT 300)
target_compile_definitions(modules_tests PRIVATE
  PLAYER_MODULE="$<TARGET_FILE:player_module>"
  RECORDER_MODULE="$<TARGET_FILE:recorder_module>"
  NAOVI_MODULE="$<TARGET_FILE:naovi_module>"
  CAMERA_MODULE="$<TARGET_FILE:camera_module>")
add_dependencies(modules_tests player_module recorder_module naovi_module camera_module)

# The camera module's V4L2 path against the fake device of tests/naovi/camera (zero copy, drops, the V3
# switch, the MMAP fallback) and the player's recorded timestamps.
naokit_add_gtest(camera_player_tests SOURCES camera_v4l2_test.cpp player_stamp_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/naovi/camera/fake_v4l2.cpp
  LIBS naokit::core naokit::naovi naokit_modules_common TIMEOUT 120)
target_include_directories(camera_player_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/naovi/camera)
target_compile_definitions(camera_player_tests PRIVATE
  PLAYER_MODULE="$<TARGET_FILE:player_module>"
  CAMERA_MODULE="$<TARGET_FILE:camera_module>")
add_dependencies(camera_player_tests player_module camera_module)
