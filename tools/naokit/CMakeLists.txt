# Every .cpp here is one subcommand (see commands.h); they are linked into the one program.
file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(naokit ${_srcs})
target_link_libraries(naokit PRIVATE naokit::core naokit::naovi naokit::naomo)
naokit_target(naokit)
install(TARGETS naokit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
