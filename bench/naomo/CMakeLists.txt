# FK of the five chains and analytic leg IK; baselines in the same program: the plain URDF-product FK
# (everywhere) and KDL's ChainFkSolverPos_recursive (host only: KDL is not built for the robot).
add_executable(naomo_bench kinematics_bench.cpp)
target_link_libraries(naomo_bench PRIVATE naokit::naomo benchmark::benchmark)
target_compile_definitions(naomo_bench PRIVATE NAOMO_MODEL_DIR="${PROJECT_SOURCE_DIR}/data/robots")
naokit_target(naomo_bench)
if(NOT CMAKE_CROSSCOMPILING)
  find_package(orocos_kdl REQUIRED)
  find_library(NAOMO_KDL_PARSER_LIBRARY kdl_parser REQUIRED)
  find_path(NAOMO_KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp REQUIRED)
  target_compile_definitions(naomo_bench PRIVATE NAOMO_BENCH_KDL=1)
  target_include_directories(naomo_bench SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS} ${NAOMO_KDL_PARSER_INCLUDE_DIR})
  target_link_libraries(naomo_bench PRIVATE ${NAOMO_KDL_PARSER_LIBRARY} ${orocos_kdl_LIBRARIES})
endif()
