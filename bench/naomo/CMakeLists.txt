# FK of the five chains and analytic leg IK; baselines in the same program: the plain URDF-product FK
# and KDL's ChainFkSolverPos_recursive (natively, and in the Geode build when KDL for i386 is installed).
add_executable(naomo_bench kinematics_bench.cpp)
target_link_libraries(naomo_bench PRIVATE naokit::naomo benchmark::benchmark)
target_compile_definitions(naomo_bench PRIVATE NAOMO_MODEL_DIR="${PROJECT_SOURCE_DIR}/data/robots")
naokit_target(naomo_bench)
# KDL for the baseline: required natively; for the Geode build only where Debian's liborocos-kdl-dev:i386
# is installed (scripts/packages.txt lists it).
if(CMAKE_CROSSCOMPILING)
  find_package(orocos_kdl QUIET)
else()
  find_package(orocos_kdl REQUIRED)
endif()
if(orocos_kdl_FOUND)
  target_compile_definitions(naomo_bench PRIVATE NAOMO_BENCH_KDL=1)
  target_include_directories(naomo_bench SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(naomo_bench PRIVATE ${orocos_kdl_LIBRARIES})
endif()
include(NaokitSubdirs)
naokit_add_subdirs()
