# Precompiled headers for the whole build (EEBALL_PCH, on by default with GCC).
#
# Most translation units include OpenCV, Eigen and toml++ (some nlohmann::json), whose parsing is
# more than half of each one's compile time. Two donor targets compile cmake/pch/eeball_pch.hxx
# once per build: one for libraries (-fPIC) and one for programs (-fPIE), as GCC only loads a
# precompiled header compiled with the same settings. eeball_use_pch() then makes every C++
# target of the project reuse the matching one.
#
# Left out, because the precompiled header was not compiled their way: sources and targets with
# compile options of their own (the SIMD levels' -march/-mavx2 sources, the fuzzers, the
# benchmarks at -O2, the AVX probe), and Config.cpp, which defines TOML_IMPLEMENTATION before it
# includes toml++. If GCC still finds a precompiled header unusable it says so (-Winvalid-pch)
# and parses the headers as usual, so a mismatch costs time, never correctness.
# The donors compile with -fno-strict-aliasing: GCC restores the optimisation settings the header
# was compiled with when it loads it, so a user's own -fno-strict-aliasing (eeball_messages gives it
# to everyone who decodes LCM: the generated decoders write doubles through int64_t pointers) would
# otherwise be dropped without a word (ball_percept_t decoded to zeros at -O3).
# GCC only: clang treats a precompiled header built with other macros or flags as an error, not
# a fallback, and its one build here (the fuzzers') compiles a part of the project only.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(EEBALL_PCH_DEFAULT ON)
else()
  set(EEBALL_PCH_DEFAULT OFF)
endif()
option(EEBALL_PCH "Precompile the common third-party headers (faster builds; GCC)" ${EEBALL_PCH_DEFAULT})

set(EEBALL_PCH_HEADER ${PROJECT_SOURCE_DIR}/cmake/pch/eeball_pch.hxx)

function(_eeball_pch_deps target)
  # what the header needs, private: nothing of it reaches the exported link interfaces
  target_include_directories(${target} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS} ${TOMLPP_INCLUDE_DIR}
                             $<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>)
  target_compile_definitions(${target} PRIVATE TOML_HEADER_ONLY=0)
endfunction()

if(EEBALL_PCH)
  add_library(eeball_pch_lib OBJECT ${PROJECT_SOURCE_DIR}/cmake/pch/pch_lib.cpp)
  add_executable(eeball_pch_exe ${PROJECT_SOURCE_DIR}/cmake/pch/pch_exe.cpp)
  foreach(donor eeball_pch_lib eeball_pch_exe)
    _eeball_pch_deps(${donor})
    target_compile_options(${donor} PRIVATE -fno-strict-aliasing)
    target_precompile_headers(${donor} PRIVATE ${EEBALL_PCH_HEADER})
    set_target_properties(${donor} PROPERTIES EXCLUDE_FROM_ALL ON)
  endforeach()
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Winvalid-pch>)
endif()

# eeball_use_pch(<dir>): every C++ target defined in <dir> and below reuses the donors' header.
function(eeball_use_pch dir)
  if(NOT EEBALL_PCH)
    return()
  endif()
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  # targets start with their directory's add_compile_options(); only options beyond those count
  get_property(dir_options DIRECTORY ${dir} PROPERTY COMPILE_OPTIONS)
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    if(t MATCHES "^eeball_pch_" OR NOT type MATCHES "^(STATIC_LIBRARY|OBJECT_LIBRARY|SHARED_LIBRARY|MODULE_LIBRARY|EXECUTABLE)$")
      continue()
    endif()
    get_target_property(options ${t} COMPILE_OPTIONS)
    get_target_property(imported ${t} IMPORTED)
    set(own_options OFF)
    if(options AND NOT "${options}" STREQUAL "${dir_options}")
      set(own_options ON)
    endif()
    if(own_options OR imported)
      continue()
    endif()
    get_target_property(sources ${t} SOURCES)
    get_target_property(source_dir ${t} SOURCE_DIR)
    foreach(s IN LISTS sources)
      if(s MATCHES "^\\$<")  # $<TARGET_OBJECTS:...>: compiled in their own target
        continue()
      endif()
      if(NOT IS_ABSOLUTE ${s})
        set(s ${source_dir}/${s})
      endif()
      get_source_file_property(source_options ${s} DIRECTORY ${source_dir} COMPILE_OPTIONS)
      if(source_options OR s MATCHES "/framework/Config\\.cpp$")
        set_source_files_properties(${s} DIRECTORY ${source_dir} PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
      endif()
    endforeach()
    _eeball_pch_deps(${t})
    if(type STREQUAL "EXECUTABLE")
      target_precompile_headers(${t} REUSE_FROM eeball_pch_exe)
    else()
      target_precompile_headers(${t} REUSE_FROM eeball_pch_lib)
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(d IN LISTS subdirs)
    eeball_use_pch(${d})
  endforeach()
endfunction()
