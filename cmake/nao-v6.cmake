# Toolchain file for the NAO V6 (Intel Atom E3845, Silvermont: SSE4.2, no AVX).
#
#   cmake -S . -B build-nao -G Ninja --toolchain cmake/nao-v6.cmake -DCMAKE_PREFIX_PATH=<LCM's prefix>
#
# Every translation unit is compiled for Silvermont and the CNN engine gets the scalar and SSE4.2
# levels only, so no binary of this build contains an AVX instruction (ctest build.no_avx checks it).
# Without a sysroot this builds with the host's x86-64 compiler against the host's libraries
# (what CI does; the binaries run on any x86-64 CPU with SSE4.2). For the robot's own libraries set
# EEBALL_NAO_SYSROOT to a sysroot of the robot's OS (e.g. one extracted from the NAO image or a
# team's SDK); packages are then searched there only.
set(CMAKE_SYSTEM_PROCESSOR x86_64)
set(CMAKE_C_FLAGS_INIT "-march=silvermont -mtune=silvermont")
set(CMAKE_CXX_FLAGS_INIT "-march=silvermont -mtune=silvermont")
set(EEBALL_CNN_MAX_LEVEL sse42 CACHE STRING "Highest CNN level compiled: the NAO V6 has no AVX" FORCE)

if(DEFINED ENV{EEBALL_NAO_SYSROOT})
  set(CMAKE_SYSTEM_NAME Linux)
  set(CMAKE_SYSROOT $ENV{EEBALL_NAO_SYSROOT})
  set(CMAKE_FIND_ROOT_PATH $ENV{EEBALL_NAO_SYSROOT})
  set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
  set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
  set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
  set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
endif()
