# Standalone build of scripts/train/engine/engine_infer (batch inference of the C++ engine for
# scripts/evaluate.py). Reuses modules/cnn's own CMakeLists (target eeball_cnn):
#   cmake -S scripts/train/engine -B build-train/engine -G Ninja && ninja -C build-train/engine
cmake_minimum_required(VERSION 3.16)
project(eeball_engine_infer CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
get_filename_component(EEBALL_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../../.." ABSOLUTE)
set(EEBALL_SIMD_RESOLVED "avx2" CACHE STRING "levels compiled into the engine (scalar, sse42, avx2)")
add_subdirectory(${EEBALL_ROOT}/modules/cnn ${CMAKE_BINARY_DIR}/cnn EXCLUDE_FROM_ALL)
target_include_directories(eeball_cnn PUBLIC ${EEBALL_ROOT}/modules)
add_executable(engine_infer engine_infer.cpp)
target_link_libraries(engine_infer PRIVATE eeball_cnn)
