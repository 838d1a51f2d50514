# Blackboard tests: unit tests of the API, the handles, events and the list encoding, and
# multi-process tests (torn values over a million writes, held frames, stale segments, attaching).
naokit_add_gtest(memory_tests
  SOURCES memory_test.cpp handles_test.cpp events_test.cpp codec_test.cpp process_test.cpp reserve_test.cpp
  LIBS naokit::core TIMEOUT 300)
# codec_test.cpp reads the private list encoding (src/broker/memory/codec.h).
target_include_directories(memory_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)

# The command-line tool against a live blackboard: native only (the test starts the tool as another
# program, which qemu-user would not emulate).
if(NOT CMAKE_CROSSCOMPILING AND TARGET naokit)
  naokit_add_gtest(memory_tool_tests SOURCES tool_test.cpp LIBS naokit::core TIMEOUT 120)
  target_compile_definitions(memory_tool_tests PRIVATE NAOKIT_TOOL="$<TARGET_FILE:naokit>")
  add_dependencies(memory_tool_tests naokit)
endif()
