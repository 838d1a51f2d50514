# Standing checks of the Geode toolchain and its emulator (cross build only).
if(NOT CMAKE_CROSSCOMPILING)
  return()
endif()

add_executable(fp_kernel_geode fp_kernel.c)
add_executable(fp_kernel_sse fp_kernel.c)
target_compile_options(fp_kernel_sse PRIVATE -msse2 -mfpmath=sse)

set(_expect ${CMAKE_CURRENT_SOURCE_DIR}/expect.sh)
# Positive control: the same program built for the Geode runs under the emulator.
add_test(NAME toolchain.geode_code_runs_under_emulator
  COMMAND ${_expect} 0 ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:fp_kernel_geode>)
# The SSE build runs under qemu's default CPU, which has SSE2 (so the binary itself is sound; this
# kernel runs no 32-bit programs natively)...
list(GET CMAKE_CROSSCOMPILING_EMULATOR 0 _qemu_bin)
add_test(NAME toolchain.sse_code_runs_with_sse_cpu COMMAND ${_expect} 0 ${_qemu_bin} $<TARGET_FILE:fp_kernel_sse>)
# ...and dies with SIGILL (exit 132) under the Geode CPU model: an SSE instruction fails the run.
add_test(NAME toolchain.emulator_traps_sse
  COMMAND ${_expect} 132 ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:fp_kernel_sse>)
# The emulator prepends itself only to targets named directly as COMMAND, so the scripts above name it.
set_tests_properties(toolchain.geode_code_runs_under_emulator toolchain.sse_code_runs_with_sse_cpu
  toolchain.emulator_traps_sse PROPERTIES TIMEOUT 60)

# qemu never traps NOPL or SSE in code paths a test does not reach: scan naokit's own target
# binaries for SSE registers and the long NOPs the Geode lacks.
find_program(NAOKIT_OBJDUMP NAMES ${NAOKIT_CROSS_PREFIX}objdump objdump REQUIRED)
get_property(_libs GLOBAL PROPERTY NAOKIT_EXPORTED_TARGETS)
set(_files)
foreach(t IN LISTS _libs)
  list(APPEND _files $<TARGET_FILE:${t}>)
endforeach()
add_test(NAME toolchain.no_sse_or_nopl_in_naokit_binaries
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scan_geode.sh ${NAOKIT_OBJDUMP} ${_files})
# Negative control: the scanner does flag the SSE build.
add_test(NAME toolchain.scan_flags_sse_binary
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scan_geode.sh ${NAOKIT_OBJDUMP} $<TARGET_FILE:fp_kernel_sse>)
set_tests_properties(toolchain.scan_flags_sse_binary PROPERTIES WILL_FAIL TRUE)
