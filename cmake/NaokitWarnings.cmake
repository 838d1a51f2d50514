# Warning and sanitizer flags for naokit's own targets (never for consumers of the package).
add_library(naokit_build_flags INTERFACE)
target_compile_options(naokit_build_flags INTERFACE -Wall -Wextra -Wpedantic)
if(NAOKIT_WERROR)
  target_compile_options(naokit_build_flags INTERFACE -Werror)
endif()
if(NAOKIT_SANITIZE)
  set(_san -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${_san})
  add_link_options(${_san})
  # At -O0 the sanitized Eigen and pixel loops ran up to 26 times slower than at -O1 (the chessboard
  # calibration test: 70.7 s against 2.7 s of CPU), and -O1 is what the AddressSanitizer documentation
  # recommends; a Debug build keeps its assertions.
  add_compile_options($<$<CONFIG:Debug>:-O1>)
endif()

# Debug information of the Debug and RelWithDebInfo builds. "lines" (-g1) keeps the line tables, which
# is all that sanitizer reports, backtraces, perf and callgrind use, and compiles 30-40 % faster than
# "full" (-g, with types and local variables, for a debugger). The Makefile, and so CI, uses "lines".
set(NAOKIT_DEBUG_INFO "full" CACHE STRING "Debug information of -g builds: full (-g) or lines (-g1)")
set_property(CACHE NAOKIT_DEBUG_INFO PROPERTY STRINGS full lines)
if(NAOKIT_DEBUG_INFO STREQUAL "lines")
  add_compile_options($<$<CONFIG:Debug,RelWithDebInfo>:-g1>)
elseif(NOT NAOKIT_DEBUG_INFO STREQUAL "full")
  message(FATAL_ERROR "NAOKIT_DEBUG_INFO is '${NAOKIT_DEBUG_INFO}': use full or lines")
endif()

# naokit_target(TARGET): applies the project's flags to one of its own targets.
function(naokit_target tgt)
  target_link_libraries(${tgt} PRIVATE $<BUILD_INTERFACE:naokit_build_flags>)
endfunction()
