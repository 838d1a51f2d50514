# naokit_find_opencv(comp...): defines IMPORTED targets naokit::opencv_<comp> from the Debian
# OpenCV component packages (libopencv-<comp>-dev), which carry no CMake config of their own.
function(naokit_find_opencv)
  find_path(NAOKIT_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
  foreach(comp IN LISTS ARGN)
    if(TARGET naokit::opencv_${comp})
      continue()
    endif()
    find_library(NAOKIT_OPENCV_${comp}_LIBRARY NAMES opencv_${comp} REQUIRED)
    add_library(naokit::opencv_${comp} UNKNOWN IMPORTED GLOBAL)
    set_target_properties(naokit::opencv_${comp} PROPERTIES
      IMPORTED_LOCATION "${NAOKIT_OPENCV_${comp}_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${NAOKIT_OPENCV_INCLUDE_DIR}"
      INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${NAOKIT_OPENCV_INCLUDE_DIR}")
    if(NOT comp STREQUAL "core")
      set_property(TARGET naokit::opencv_${comp} APPEND PROPERTY INTERFACE_LINK_LIBRARIES naokit::opencv_core)
    endif()
  endforeach()
endfunction()
