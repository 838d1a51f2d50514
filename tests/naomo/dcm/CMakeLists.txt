naokit_add_gtest(naomo_dcm_tests SOURCES timeline_test.cpp kinematic_sim_test.cpp lola_test.cpp replay_test.cpp
  LIBS naokit::naomo naokit::core)
