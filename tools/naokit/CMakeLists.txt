add_executable(naokit main.cpp)
target_link_libraries(naokit PRIVATE naokit::core)
naokit_target(naokit)
install(TARGETS naokit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
