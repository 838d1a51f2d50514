# Host only: KDL (Debian's liborocos-kdl-dev, libkdl-parser-dev) is not built for the robot.
if(CMAKE_CROSSCOMPILING)
  return()
endif()
# orocos_kdl's config sets orocos_kdl_INCLUDE_DIRS / orocos_kdl_LIBRARIES (target orocos-kdl).
# kdl_parser's catkin/ament config needs Python's ament_package, which Debian does not install:
# find its library and header directly.
find_package(orocos_kdl REQUIRED)
find_library(NAOMO_KDL_PARSER_LIBRARY kdl_parser REQUIRED)
find_path(NAOMO_KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp REQUIRED)
naokit_add_gtest(naomo_kdl_tests SOURCES kdl_test.cpp model_vs_urdf_test.cpp
  LIBS naokit::naomo ${NAOMO_KDL_PARSER_LIBRARY} ${orocos_kdl_LIBRARIES})
target_include_directories(naomo_kdl_tests SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS} ${NAOMO_KDL_PARSER_INCLUDE_DIR})
target_compile_definitions(naomo_kdl_tests PRIVATE NAOMO_MODEL_DIR="${PROJECT_SOURCE_DIR}/data/robots")
