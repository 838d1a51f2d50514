# naokit_add_gtest(NAME SOURCES src... LIBS lib... [LABELS l...]): one GoogleTest program, its cases
# discovered as separate ctest tests (through the emulator in the cross build). Tests find the
# recorded data through NAOKIT_DATA_DIR.
# NAOKIT_UNITY_TESTS compiles a test program's files in batches of four, so the GoogleTest, Eigen and
# OpenCV headers are parsed once per batch rather than once per file.
option(NAOKIT_UNITY_TESTS "Compile each test program's sources in unity batches" OFF)
function(naokit_add_gtest name)
  cmake_parse_arguments(A "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE NAOKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  naokit_target(${name})
  if(NAOKIT_UNITY_TESTS)
    set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)
  endif()
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 300)
  endif()
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120
    PROPERTIES ENVIRONMENT "NAOKIT_DATA_DIR=${NAOKIT_DATA_DIR}" TIMEOUT ${A_TIMEOUT} LABELS "${A_LABELS}")
endfunction()

include(NaokitSubdirs)
naokit_add_subdirs()
