cmake_minimum_required(VERSION 3.20)
project(eeball LANGUAGES C CXX)

# ---------------------------------------------------------------------------
# Options
# ---------------------------------------------------------------------------
set(EEBALL_SIMD_LEVEL "auto" CACHE STRING
    "Highest SIMD level compiled into the CNN engine: auto, scalar, sse42, avx2")
set_property(CACHE EEBALL_SIMD_LEVEL PROPERTY STRINGS auto scalar sse42 avx2)
option(EEBALL_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(EEBALL_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

if(EEBALL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Resolve "auto" to what the build machine can run.
if(EEBALL_SIMD_LEVEL STREQUAL "auto")
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_FLAGS "")
  check_cxx_source_runs("int main(){__builtin_cpu_init();return (__builtin_cpu_supports(\"avx2\")&&__builtin_cpu_supports(\"fma\"))?0:1;}" EEBALL_CPU_HAS_AVX2)
  check_cxx_source_runs("int main(){__builtin_cpu_init();return __builtin_cpu_supports(\"sse4.2\")?0:1;}" EEBALL_CPU_HAS_SSE42)
  if(EEBALL_CPU_HAS_AVX2)
    set(EEBALL_SIMD_RESOLVED avx2)
  elseif(EEBALL_CPU_HAS_SSE42)
    set(EEBALL_SIMD_RESOLVED sse42)
  else()
    set(EEBALL_SIMD_RESOLVED scalar)
  endif()
else()
  set(EEBALL_SIMD_RESOLVED ${EEBALL_SIMD_LEVEL})
endif()
if(NOT EEBALL_SIMD_RESOLVED MATCHES "^(scalar|sse42|avx2)$")
  message(FATAL_ERROR "EEBALL_SIMD_LEVEL must be auto, scalar, sse42 or avx2 (got '${EEBALL_SIMD_LEVEL}')")
endif()
message(STATUS "CNN engine SIMD level: ${EEBALL_SIMD_RESOLVED}")

# ---------------------------------------------------------------------------
# Dependencies (DESIGN.md): LCM from the official wheel in .venv, OpenCV, Eigen
# ---------------------------------------------------------------------------
find_package(lcm 1.5.3 REQUIRED CONFIG)
include(${LCM_USE_FILE})
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Java 11 COMPONENTS Development)
find_path(TOMLPP_INCLUDE_DIR toml++/toml.h REQUIRED)

# ---------------------------------------------------------------------------
# Messages: C++ headers, Python package and a Java jar for lcm-spy
# ---------------------------------------------------------------------------
file(GLOB EEBALL_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/messages/*.lcm)
set(EEBALL_LCMTYPES_DIR ${CMAKE_BINARY_DIR}/lcmtypes)
lcm_wrap_types(
  CPP_HEADERS spl_cpp_headers
  PYTHON_SOURCES spl_python_sources
  JAVA_SOURCES spl_java_sources
  DESTINATION ${EEBALL_LCMTYPES_DIR}
  ${EEBALL_LCM_FILES})
lcm_add_library(spl_messages CPP ${spl_cpp_headers})
target_include_directories(spl_messages INTERFACE ${EEBALL_LCMTYPES_DIR})
add_custom_target(spl_python ALL DEPENDS ${spl_python_sources})
# lcm-gen --python-no-init leaves the package without __init__.py
add_custom_command(TARGET spl_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E touch ${EEBALL_LCMTYPES_DIR}/spl/__init__.py)

if(Java_FOUND)
  include(UseJava)
  get_target_property(LCM_JAR lcm-java JAR_FILE)
  add_jar(spl_types_jar SOURCES ${spl_java_sources} INCLUDE_JARS ${LCM_JAR}
          OUTPUT_NAME spl_types OUTPUT_DIR ${CMAKE_BINARY_DIR}/lcmtypes)
else()
  message(WARNING "No Java compiler: the lcm-spy types jar is not built")
endif()

# ---------------------------------------------------------------------------
# Code
# ---------------------------------------------------------------------------
# EEBALL_SKIP: folders left out of this build (work in progress elsewhere)
set(EEBALL_SKIP "" CACHE STRING "modules/ and test/ folders to leave out, e.g. \"cnn;perception\"")
foreach(dir framework image representations infrastructure cnn perception modeling behaviour processes)
  if(EXISTS ${CMAKE_SOURCE_DIR}/modules/${dir}/CMakeLists.txt AND NOT dir IN_LIST EEBALL_SKIP)
    add_subdirectory(modules/${dir})
  endif()
endforeach()

enable_testing()
add_subdirectory(test)
if(EEBALL_FUZZ)
  add_subdirectory(fuzz)
endif()
