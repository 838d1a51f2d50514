# naokit_cli: the subcommand registry of the command-line programs.
add_library(naokit_cli STATIC cli.cpp)
target_include_directories(naokit_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
naokit_target(naokit_cli)

# naokit_tool(NAME LIBS...): a program made of every .cpp in the calling folder, one subcommand each.
function(naokit_tool name)
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_executable(${name} ${_srcs})
  target_link_libraries(${name} PRIVATE naokit_cli ${ARGN})
  naokit_target(${name})
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()
