# Installs the libraries, headers and the CMake package, so that an outside project can write
#   find_package(naokit REQUIRED)  target_link_libraries(x naokit::naovi)
include(CMakePackageConfigHelpers)
get_property(_targets GLOBAL PROPERTY NAOKIT_EXPORTED_TARGETS)
install(TARGETS ${_targets} EXPORT naokitTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/naokit PATTERN "*.py" EXCLUDE)
# naokit_build_flags and naokit_urdfdom are build-only helpers; the package re-creates the latter.
install(TARGETS naokit_build_flags naokit_urdfdom EXPORT naokitTargets)

set(_cfgdir ${CMAKE_INSTALL_LIBDIR}/cmake/naokit)
install(EXPORT naokitTargets NAMESPACE naokit:: DESTINATION ${_cfgdir})
configure_package_config_file(cmake/naokitConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/naokitConfig.cmake
  INSTALL_DESTINATION ${_cfgdir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/naokitConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/naokitConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/naokitConfigVersion.cmake
  cmake/NaokitFindOpenCV.cmake DESTINATION ${_cfgdir})
