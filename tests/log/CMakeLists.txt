naokit_add_gtest(log_tests SOURCES log_format_test.cpp log_damage_test.cpp LIBS naokit::core)
# naokit logs replayed through naovi's camera replay (naovi/camera/log_source.h).
naokit_add_gtest(log_replay_tests SOURCES log_replay_test.cpp LIBS naokit::core naokit::naovi)

# `naokit log` end to end on the B-Human 2009 log (through the emulator in the cross build).
if(TARGET naokit)
  add_test(NAME log.cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:naokit> ${NAOKIT_DATA_DIR}
    ${CMAKE_CROSSCOMPILING_EMULATOR})
  set_tests_properties(log.cli PROPERTIES TIMEOUT 600)
endif()
