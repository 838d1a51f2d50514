# hello_module: builds inside the naokit tree (where naokit::core is a target) and, copied into a
# team's own repository, as a project of its own against an installed naokit:
#   cmake -S hello_module -B build -DCMAKE_PREFIX_PATH=/path/to/naokit/prefix && cmake --build build
cmake_minimum_required(VERSION 3.25)
if(NOT TARGET naokit::core)
  project(hello_module LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 17)
  find_package(naokit REQUIRED)
endif()

# A MODULE library: loaded by the broker with dlopen, never linked into a program.
add_library(hello_module MODULE hello_module.cpp)
target_link_libraries(hello_module PRIVATE naokit::core)
# Only the entry point needs to be visible.
set_target_properties(hello_module PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
if(COMMAND naokit_target)
  naokit_target(hello_module)  # the tree's warning flags
endif()
