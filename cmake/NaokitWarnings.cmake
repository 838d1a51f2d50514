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

# naokit_target(TARGET): applies the project's flags to one of its own targets.
function(naokit_target tgt)
  target_link_libraries(${tgt} PRIVATE $<BUILD_INTERFACE:naokit_build_flags>)
endfunction()
