naokit_add_gtest(naomo_kinematics_tests
  SOURCES model_test.cpp fk_test.cpp fast_trig_test.cpp ik_test.cpp balance_test.cpp camera_test.cpp bhuman2009_test.cpp
  LIBS naokit::naomo)
target_compile_definitions(naomo_kinematics_tests PRIVATE NAOMO_MODEL_DIR="${PROJECT_SOURCE_DIR}/data/robots")
