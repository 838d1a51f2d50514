# naokit_add_gtest(NAME SOURCES src... LIBS lib... [LABELS l...]): one GoogleTest program, its cases
# discovered as separate ctest tests (through the emulator in the cross build). Tests find the
# recorded data through NAOKIT_DATA_DIR.
function(naokit_add_gtest name)
  cmake_parse_arguments(A "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE NAOKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  naokit_target(${name})
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 300)
  endif()
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120
    PROPERTIES ENVIRONMENT "NAOKIT_DATA_DIR=${NAOKIT_DATA_DIR}" TIMEOUT ${A_TIMEOUT} LABELS "${A_LABELS}")
endfunction()

include(NaokitSubdirs)
naokit_add_subdirs()
