# Toolchain file for 64-bit ARM Linux (AArch64 with NEON): e.g. the Booster K1/T1's Jetson Orin
# (Cortex-A78AE). Debian's cross compiler (g++-aarch64-linux-gnu); the CNN engine gets the scalar and
# neon levels (EEBALL_CNN_MAX_LEVEL neon). docs/arm64.md has the whole recipe.
#
#   cmake -S . -B build-aarch64 -G Ninja --toolchain cmake/aarch64-linux-gnu.cmake \
#         -DEEBALL_AARCH64_DEPS=<tree> -Dlcm_DIR=<arm64 LCM>/lib/lcm/cmake -DEEBALL_HOST_LCM_GEN=<x86 lcm-gen>
#
# Where the arm64 libraries come from (one of):
#  - EEBALL_AARCH64_DEPS: a folder with Debian's arm64 packages extracted into it (usr/lib/aarch64-linux-gnu,
#    usr/include, ...; scripts/cross-test.sh makes one in build-aarch64/_deps). Debian's arm64 OpenCV cannot be
#    installed beside the amd64 one (its imgcodecs needs libgdal32, which is not co-installable), and its
#    OpenCVConfig.cmake needs every module's library, so OpenCV is found by cmake/aarch64-debian/OpenCVConfig.cmake.
#    The C library and libstdc++ are the cross compiler's own (/usr/aarch64-linux-gnu).
#  - EEBALL_AARCH64_SYSROOT: a sysroot of the robot's OS (e.g. one extracted from a team's Jetson image, with its
#    OpenCV, glib and toml++ headers): packages are then searched there only, as with cmake/nao-v6.cmake.
# Both may also be given as environment variables. Tests run under qemu-user where it is installed
# (CMAKE_CROSSCOMPILING_EMULATOR; QEMU_LD_PREFIX is the deps folder or the sysroot).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(EEBALL_AARCH64_TRIPLE aarch64-linux-gnu CACHE STRING "Prefix of the cross compiler's programs")
set(CMAKE_C_COMPILER ${EEBALL_AARCH64_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${EEBALL_AARCH64_TRIPLE}-g++)
set(EEBALL_CNN_MAX_LEVEL neon CACHE STRING "Highest CNN level compiled: AArch64 has scalar and neon" FORCE)

foreach(_v EEBALL_AARCH64_DEPS EEBALL_AARCH64_SYSROOT)
  if(NOT DEFINED ${_v} AND DEFINED ENV{${_v}})
    set(${_v} $ENV{${_v}})
  endif()
endforeach()
# try_compile projects (compiler checks) see the toolchain file again, with these
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES EEBALL_AARCH64_DEPS EEBALL_AARCH64_SYSROOT EEBALL_AARCH64_TRIPLE)

if(EEBALL_AARCH64_SYSROOT)
  set(CMAKE_SYSROOT ${EEBALL_AARCH64_SYSROOT})
  set(CMAKE_FIND_ROOT_PATH ${EEBALL_AARCH64_SYSROOT})
  set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
  set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
  set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
  set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
  set(_eeball_qemu_prefix ${EEBALL_AARCH64_SYSROOT})
elseif(EEBALL_AARCH64_DEPS)
  # the arm64 libraries' own dependencies (libgdal, libtiff, ...) are resolved in the tree at link time
  set(_eeball_libs "${EEBALL_AARCH64_DEPS}/usr/lib/aarch64-linux-gnu")
  set(_eeball_link "-Wl,-rpath-link,${_eeball_libs}:${EEBALL_AARCH64_DEPS}/lib/aarch64-linux-gnu:${EEBALL_AARCH64_DEPS}/usr/lib")
  set(CMAKE_EXE_LINKER_FLAGS_INIT "${_eeball_link}")
  set(CMAKE_SHARED_LINKER_FLAGS_INIT "${_eeball_link}")
  set(CMAKE_MODULE_LINKER_FLAGS_INIT "${_eeball_link}")
  # the tree's architecture-specific headers (fastrtps/config.h, dds/config.h, openssl/opensslconf.h), which a
  # native compiler finds in /usr/include/aarch64-linux-gnu: after the cross compiler's own, so that the C
  # library's headers stay its own
  set(CMAKE_C_FLAGS_INIT "-idirafter ${EEBALL_AARCH64_DEPS}/usr/include/aarch64-linux-gnu")
  set(CMAKE_CXX_FLAGS_INIT "-idirafter ${EEBALL_AARCH64_DEPS}/usr/include/aarch64-linux-gnu")
  # the tree first; header-only and architecture-independent packages (Eigen, toml++, nlohmann-json) from
  # the host's /usr, as the cross compiler itself reads /usr/include
  set(CMAKE_FIND_ROOT_PATH ${EEBALL_AARCH64_DEPS} /)
  set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
  if(NOT DEFINED OpenCV_DIR)
    set(OpenCV_DIR ${CMAKE_CURRENT_LIST_DIR}/aarch64-debian)
  endif()
  set(_eeball_qemu_prefix ${EEBALL_AARCH64_DEPS})
else()
  # neither: the cross compiler's defaults (e.g. arm64 packages installed through Debian multiarch)
  set(_eeball_qemu_prefix /usr/${EEBALL_AARCH64_TRIPLE})
endif()

find_program(EEBALL_QEMU_AARCH64 qemu-aarch64 qemu-aarch64-static)
find_program(EEBALL_ENV env)
if(EEBALL_QEMU_AARCH64 AND EEBALL_ENV)
  # the prefix through the environment, not qemu's -L: tests that hand the command to `cmake -P`
  # (test/common/expect_exit.cmake) would have cmake take -L as its own option
  set(CMAKE_CROSSCOMPILING_EMULATOR ${EEBALL_ENV};QEMU_LD_PREFIX=${_eeball_qemu_prefix};${EEBALL_QEMU_AARCH64})
endif()
