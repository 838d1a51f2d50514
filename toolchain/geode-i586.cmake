# Cross build for the Nao V3 head: AMD Geode LX 500 MHz, i586 class with MMX and 3DNow!, no SSE.
#
#   cmake -S . -B build-geode -DCMAKE_TOOLCHAIN_FILE=toolchain/geode-i586.cmake
#
# Variables a team may set (on the command line or in the environment of the first configure):
#   NAOKIT_CROSS_PREFIX   compiler prefix, default "i686-linux-gnu-" (Debian's g++-i686-linux-gnu);
#                         may be a full path prefix such as /opt/nao-ctc/bin/i686-aldebaran-linux-gnu-
#   NAOKIT_SYSROOT        a sysroot with the robot's libc and libraries (empty: Debian multiarch,
#                         libraries from /usr/lib/i386-linux-gnu)
#   NAOKIT_GEODE_FLAGS    target flags, default "-march=geode -mtune=geode -mfpmath=387"
#   NAOKIT_QEMU           emulator command for running target binaries on the host (tests);
#                         default "qemu-i386 -cpu athlon,-sse,-sse2,family=5,model=10"; empty disables
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR i686)

foreach(var NAOKIT_CROSS_PREFIX NAOKIT_SYSROOT NAOKIT_GEODE_FLAGS NAOKIT_QEMU)
  if(NOT DEFINED ${var} AND DEFINED ENV{${var}})
    set(${var} "$ENV{${var}}")
  endif()
endforeach()
if(NOT DEFINED NAOKIT_CROSS_PREFIX)
  set(NAOKIT_CROSS_PREFIX "i686-linux-gnu-")
endif()
if(NOT DEFINED NAOKIT_GEODE_FLAGS)
  set(NAOKIT_GEODE_FLAGS "-march=geode -mtune=geode -mfpmath=387")
endif()
# try_compile projects re-read this file: pass our variables on to them.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES
  NAOKIT_CROSS_PREFIX NAOKIT_SYSROOT NAOKIT_GEODE_FLAGS NAOKIT_QEMU)

set(CMAKE_C_COMPILER "${NAOKIT_CROSS_PREFIX}gcc")
set(CMAKE_CXX_COMPILER "${NAOKIT_CROSS_PREFIX}g++")
set(CMAKE_C_FLAGS_INIT "${NAOKIT_GEODE_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT "${NAOKIT_GEODE_FLAGS}")

if(NAOKIT_SYSROOT)
  set(CMAKE_SYSROOT "${NAOKIT_SYSROOT}")
  set(CMAKE_FIND_ROOT_PATH "${NAOKIT_SYSROOT}")
  set(_qemu_ld_prefix "-L ${NAOKIT_SYSROOT}")
else()
  # Debian multiarch: target libraries live beside the host's under /usr/lib/i386-linux-gnu.
  set(CMAKE_LIBRARY_ARCHITECTURE i386-linux-gnu)
  set(CMAKE_FIND_ROOT_PATH /usr/i686-linux-gnu /)
  set(_qemu_ld_prefix "")
endif()
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
set(CMAKE_IGNORE_PATH /usr/lib/x86_64-linux-gnu /lib/x86_64-linux-gnu /usr/include/x86_64-linux-gnu)

# qemu 7.2 has no Geode model and its default CPU has SSE2. This model has CMOV, MMX and 3DNow! and
# traps every SSE instruction (pentium3 and athlon,-sse2 would still run SSE2 code).
if(NOT DEFINED NAOKIT_QEMU)
  set(NAOKIT_QEMU "qemu-i386 -cpu athlon,-sse,-sse2,family=5,model=10")
endif()
if(NAOKIT_QEMU)
  separate_arguments(_qemu UNIX_COMMAND "${NAOKIT_QEMU} ${_qemu_ld_prefix}")
  set(CMAKE_CROSSCOMPILING_EMULATOR ${_qemu})
endif()
