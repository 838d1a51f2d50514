# MuJoCo backend tests (host only: libmujoco is not built for the robot).
if(CMAKE_CROSSCOMPILING OR NOT TARGET naokit_naomo_host)
  return()
endif()
naokit_add_gtest(naomo_mujoco_tests SOURCES mujoco_backend_test.cpp
  LIBS naokit::naomo naokit_naomo_host naokit::core)
target_compile_definitions(naomo_mujoco_tests PRIVATE NAOMO_MJCF_DIR="${PROJECT_SOURCE_DIR}/data/robots/mjcf"
  NAOMO_MODEL_DIR="${PROJECT_SOURCE_DIR}/data/robots")
naokit_add_gtest(naomo_mujoco_walk_tests SOURCES walk_test.cpp
  LIBS naokit::naomo naokit_naomo_host naokit::core)
target_compile_definitions(naomo_mujoco_walk_tests PRIVATE NAOMO_MJCF_DIR="${PROJECT_SOURCE_DIR}/data/robots/mjcf"
  NAOMO_MODEL_DIR="${PROJECT_SOURCE_DIR}/data/robots")
naokit_add_gtest(naomo_mujoco_kick_tests SOURCES kick_test.cpp
  LIBS naokit::naomo naokit_naomo_host naokit::core)
target_compile_definitions(naomo_mujoco_kick_tests PRIVATE NAOMO_MJCF_DIR="${PROJECT_SOURCE_DIR}/data/robots/mjcf"
  NAOMO_MODEL_DIR="${PROJECT_SOURCE_DIR}/data/robots")
naokit_add_gtest(naomo_mujoco_getup_tests SOURCES getup_test.cpp
  LIBS naokit::naomo naokit_naomo_host naokit::core)
target_compile_definitions(naomo_mujoco_getup_tests PRIVATE NAOMO_MJCF_DIR="${PROJECT_SOURCE_DIR}/data/robots/mjcf"
  NAOMO_MODEL_DIR="${PROJECT_SOURCE_DIR}/data/robots")
# The walk-sim tool end to end: a short straight walk on MuJoCo must not fall (exit code 0, JSON).
if(TARGET naomo)
  add_test(NAME naomo_walk_sim_mujoco_straight
    COMMAND naomo walk-sim --backend mujoco --scenario straight --distance 0.5 --speed 0.2 --json)
  set_tests_properties(naomo_walk_sim_mujoco_straight PROPERTIES TIMEOUT 120
    PASS_REGULAR_EXPRESSION "\"fell\": false, \"completed\": true")
  # The kick scenario end to end (ball scene): no fall, the kick completes.
  add_test(NAME naomo_walk_sim_mujoco_kick COMMAND naomo walk-sim --backend mujoco --scenario kick --json)
  set_tests_properties(naomo_walk_sim_mujoco_kick PROPERTIES TIMEOUT 120
    PASS_REGULAR_EXPRESSION "\"fell\": false, \"completed\": true.*\"kick_done\": true")
endif()
