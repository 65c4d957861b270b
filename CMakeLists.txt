cmake_minimum_required(VERSION 3.24)  # $<LINK_LIBRARY:WHOLE_ARCHIVE,...> in exported targets
project(eeball VERSION 0.7.0 LANGUAGES C CXX)

# ---------------------------------------------------------------------------
# Options
# ---------------------------------------------------------------------------
# No CPU probing at build time: every level up to this one is compiled and BallNetwork picks the
# best one the running CPU supports (a cross build for the NAO sets sse42, see cmake/nao-v6.cmake;
# an AArch64 build has scalar and neon, see cmake/aarch64-linux-gnu.cmake).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  set(EEBALL_TARGET_AARCH64 ON)
  set(_eeball_default_level neon)
else()
  set(EEBALL_TARGET_AARCH64 OFF)
  set(_eeball_default_level avx2)
endif()
set(EEBALL_CNN_MAX_LEVEL "${_eeball_default_level}" CACHE STRING
    "Highest SIMD level compiled into the CNN engine (all lower ones are compiled too): scalar, sse42, avx2 (x86-64); scalar, neon (AArch64)")
set_property(CACHE EEBALL_CNN_MAX_LEVEL PROPERTY STRINGS scalar sse42 avx2 neon)
if(EEBALL_TARGET_AARCH64 AND NOT EEBALL_CNN_MAX_LEVEL MATCHES "^(scalar|neon)$")
  message(FATAL_ERROR "EEBALL_CNN_MAX_LEVEL must be scalar or neon on AArch64 (got '${EEBALL_CNN_MAX_LEVEL}')")
elseif(NOT EEBALL_TARGET_AARCH64 AND NOT EEBALL_CNN_MAX_LEVEL MATCHES "^(scalar|sse42|avx2)$")
  message(FATAL_ERROR "EEBALL_CNN_MAX_LEVEL must be scalar, sse42 or avx2 on x86-64 (got '${EEBALL_CNN_MAX_LEVEL}'; neon is the AArch64 level)")
endif()
option(EEBALL_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(EEBALL_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(EEBALL_BUILD_TESTS "Build the ctest suite" ON)
option(EEBALL_ROS2 "Build the ROS 2 bridge on Cyclone DDS (cyclonedds-dev, cyclonedds-tools; docs/ros2.md)" ON)
option(EEBALL_ROS2_FASTDDS "Build the Fast DDS peer ros2_cdr_pipe (libfastrtps-dev; docs/ros2.md)" ON)
# a sanitized or cross-compiled extension cannot be imported by the build machine's Python
if(EEBALL_SANITIZE OR CMAKE_CROSSCOMPILING)
  set(_eeball_python_default OFF)
else()
  set(_eeball_python_default ON)
endif()
option(EEBALL_PYTHON "Build the Python bindings eeball.native (src/eeball/python)" ${_eeball_python_default})

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # the static libraries can go into a team's shared objects
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# Sanitized code compiles at -O1 with line tables only (-g1) whatever the build type: about half the
# compile time of RelWithDebInfo's -O2 -g, reports still name file:line, and -O1 is what the ASan
# documentation recommends (the CNN engine drops its usual -O3 there, src/eeball/cnn/CMakeLists.txt).
set(EEBALL_SANITIZE_CODEGEN "-O1;-g1" CACHE STRING "Optimisation and debug-info flags of EEBALL_SANITIZE builds")
if(EEBALL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
                      ${EEBALL_SANITIZE_CODEGEN})
  add_link_options(-fsanitize=address,undefined)
endif()
# The CNN engine's sources and its kernel test instantiate thousands of intrinsics; clang's
# pointer-overflow and object-size checks (and the others listed, which such code cannot trip: no
# virtual calls, no VLAs, no nonnull attributes) blew them up to ~9 CPU minutes per source under
# ASan + UBSan (ASan alone: 24 s; ASan + the UBSan checks that remain: 34-47 s). They keep ASan and
# the rest of UBSan; the GCC NAO build runs the same kernels' templates with all of UBSan.
set(EEBALL_SANITIZE_SIMD_OPTIONS "")
if(EEBALL_SANITIZE AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(EEBALL_SANITIZE_SIMD_OPTIONS
      -fno-sanitize=pointer-overflow,object-size,vptr,function,nonnull-attribute,returns-nonnull-attribute,vla-bound)
endif()

include(GNUInstallDirs)
# Installed binaries find config/ and the models here (src/eeball/framework/DataPaths.h).
set(EEBALL_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/eeball)
set(EEBALL_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/eeball)

# ---------------------------------------------------------------------------
# Dependencies: LCM from the official wheel in .venv, OpenCV, Eigen, toml++
# ---------------------------------------------------------------------------
find_package(lcm 1.5.3 REQUIRED CONFIG)
include(${LCM_USE_FILE})
# A cross build links the target's LCM (e.g. the arm64 wheel) but runs the build machine's lcm-gen (same
# version: the generated headers are the same text) to generate the message types.
if(CMAKE_CROSSCOMPILING)
  find_program(EEBALL_HOST_LCM_GEN lcm-gen DOC "lcm-gen of the build machine (LCM 1.5.3), for cross builds")
  if(NOT EEBALL_HOST_LCM_GEN)
    message(FATAL_ERROR "cross build: set EEBALL_HOST_LCM_GEN to the build machine's lcm-gen (e.g. .venv/bin/lcm-gen)")
  endif()
  set_target_properties(lcm-gen PROPERTIES IMPORTED_LOCATION "${EEBALL_HOST_LCM_GEN}"
                                           IMPORTED_LOCATION_RELEASE "${EEBALL_HOST_LCM_GEN}")
endif()
# installed programs keep finding liblcm where they were linked against it (the LCM wheel in .venv,
# which CMake's INSTALL_RPATH_USE_LINK_PATH skips because it lies inside the source tree)
get_target_property(EEBALL_LCM_LIBRARY lcm LOCATION)
get_filename_component(EEBALL_LCM_LIBDIR ${EEBALL_LCM_LIBRARY} DIRECTORY)
set(CMAKE_INSTALL_RPATH ${EEBALL_LCM_LIBDIR})
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(Java 11 COMPONENTS Development)
find_path(TOMLPP_INCLUDE_DIR toml++/toml.h REQUIRED)
# The ROS 2 bridge's DDS implementations (Debian packages that scripts/setup.sh installs): where one
# is missing, the part that needs it is left out with a warning, the rest builds.
if(EEBALL_ROS2)
  find_package(CycloneDDS QUIET CONFIG)
  find_program(EEBALL_IDLC idlc)  # Cyclone's IDL compiler (cyclonedds-tools)
  if(NOT CycloneDDS_FOUND OR NOT EEBALL_IDLC)
    message(WARNING "Cyclone DDS not found (apt install cyclonedds-dev cyclonedds-tools): no ros2_bridge")
    set(EEBALL_ROS2 OFF)
  endif()
endif()
if(EEBALL_ROS2_FASTDDS)
  find_package(fastrtps QUIET CONFIG)
  if(NOT fastrtps_FOUND)
    message(WARNING "Fast DDS not found (apt install libfastrtps-dev): no ros2_cdr_pipe")
    set(EEBALL_ROS2_FASTDDS OFF)
  endif()
endif()

include(cmake/EeballTargets.cmake)
include(cmake/EeballPch.cmake)

# ---------------------------------------------------------------------------
# Messages: C++ headers (eeball::messages), Python package and a Java jar for lcm-spy
# ---------------------------------------------------------------------------
file(GLOB EEBALL_LCM_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/messages/*.lcm)
set(EEBALL_LCMTYPES_DIR ${PROJECT_BINARY_DIR}/lcmtypes)
lcm_wrap_types(
  CPP_HEADERS spl_cpp_headers
  PYTHON_SOURCES spl_python_sources
  JAVA_SOURCES spl_java_sources
  DESTINATION ${EEBALL_LCMTYPES_DIR}
  ${EEBALL_LCM_FILES})
add_custom_target(eeball_lcm_cpp_headers DEPENDS ${spl_cpp_headers})
add_library(eeball_messages INTERFACE)
add_dependencies(eeball_messages eeball_lcm_cpp_headers)
target_include_directories(eeball_messages INTERFACE
  $<BUILD_INTERFACE:${EEBALL_LCMTYPES_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/eeball/lcmtypes>)
target_link_libraries(eeball_messages INTERFACE lcm)
# lcm_coretypes.h decodes double/float arrays through int64_t/int32_t pointers: without this, GCC's
# strict-aliasing optimisation may drop those writes (seen in the robot_state_t decoder at -O2)
target_compile_options(eeball_messages INTERFACE -fno-strict-aliasing)
eeball_export(eeball_messages messages)
install(DIRECTORY ${EEBALL_LCMTYPES_DIR}/spl DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/eeball/lcmtypes
        FILES_MATCHING PATTERN "*.hpp")

add_custom_target(spl_python ALL DEPENDS ${spl_python_sources})
# lcm-gen --python-no-init leaves the package without __init__.py
add_custom_command(TARGET spl_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E touch ${EEBALL_LCMTYPES_DIR}/spl/__init__.py)

if(Java_FOUND)
  include(UseJava)
  get_target_property(LCM_JAR lcm-java JAR_FILE)
  add_jar(spl_types_jar SOURCES ${spl_java_sources} INCLUDE_JARS ${LCM_JAR}
          OUTPUT_NAME spl_types OUTPUT_DIR ${EEBALL_LCMTYPES_DIR})
  install_jar(spl_types_jar DESTINATION ${EEBALL_INSTALL_DATADIR}/java)
else()
  message(WARNING "No Java compiler: the lcm-spy types jar is not built")
endif()

# ---------------------------------------------------------------------------
# Code: one folder per library, in dependency order (docs/architecture.md)
# ---------------------------------------------------------------------------
foreach(dir framework commandline representations image kinematics cnn infrastructure perception modeling behaviour
           processes camera ros2)
  add_subdirectory(src/eeball/${dir})
endforeach()
if(EEBALL_PYTHON)
  add_subdirectory(src/eeball/python)
endif()

# ---------------------------------------------------------------------------
# Install: headers, configs and models, the CMake package
# ---------------------------------------------------------------------------
install(DIRECTORY src/eeball DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h"
        PATTERN "src/eeball/cnn/src" EXCLUDE     # the engine's kernels are private
        PATTERN "tools" EXCLUDE)
# What a robot needs: the configs and the shipped networks. Not the engine's test vectors (a 3.5 MB
# parity fixture of the source tree's tests) nor any record of how a network was chosen (those are
# in experiments/, outside config/); scripts/test.sh checks the installed prefix for them.
install(DIRECTORY config/ DESTINATION ${EEBALL_INSTALL_DATADIR}/config
        PATTERN "test_vectors.bin" EXCLUDE
        PATTERN "records" EXCLUDE
        PATTERN "DECISION*.md" EXCLUDE
        PATTERN "REPORT*.md" EXCLUDE)
install(FILES src/eeball/cnn/MODEL_FORMAT.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

install(EXPORT eeballTargets NAMESPACE eeball:: DESTINATION ${EEBALL_INSTALL_CMAKEDIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/eeballConfig.cmake.in ${PROJECT_BINARY_DIR}/eeballConfig.cmake
  INSTALL_DESTINATION ${EEBALL_INSTALL_CMAKEDIR}
  PATH_VARS EEBALL_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/eeballConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/eeballConfig.cmake ${PROJECT_BINARY_DIR}/eeballConfigVersion.cmake
        DESTINATION ${EEBALL_INSTALL_CMAKEDIR})

if(EEBALL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
if(EEBALL_FUZZ)
  add_subdirectory(fuzz)
endif()
eeball_use_pch(${PROJECT_SOURCE_DIR})
