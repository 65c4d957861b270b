# The early-exit CNN inference engine (docs/cnn.md, MODEL_FORMAT.md).
# Every level up to EEBALL_CNN_MAX_LEVEL is compiled (scalar < sse42 < avx2), each source with its
# own flags; at run time BallNetwork picks the best level the CPU supports.
set(EEBALL_CNN_SSE42_FLAGS -march=silvermont -mtune=silvermont CACHE STRING "Flags of the SSE4.2 level (NAO V6 Atom)")
# -mtune only schedules (the code runs on any AVX2+FMA CPU); tuned for Sapphire Rapids, where the
# full pass was 1.4 % faster than with the generic tuning (docs/cnn.md)
set(EEBALL_CNN_AVX2_FLAGS -mavx2 -mfma -mtune=sapphirerapids CACHE STRING "Flags of the AVX2 level")

# -O3 for the engine, except in sanitizer builds: there EEBALL_SANITIZE_CODEGEN (-O1) applies, as everywhere
# else (ASan at -O3 took 2-7 CPU minutes per level source and for BallNetwork.cpp; the kernels are intrinsics)
if(EEBALL_SANITIZE)
  set(EEBALL_CNN_OPT ${EEBALL_SANITIZE_SIMD_OPTIONS})
else()
  set(EEBALL_CNN_OPT -O3)
endif()
add_library(eeball_cnn STATIC src/BallNetwork.cpp src/ModelFile.cpp src/Reference.cpp src/TestVectors.cpp)
target_compile_options(eeball_cnn PRIVATE ${EEBALL_CNN_OPT})

set(EEBALL_CNN_LEVELS scalar)
if(EEBALL_CNN_MAX_LEVEL STREQUAL "sse42" OR EEBALL_CNN_MAX_LEVEL STREQUAL "avx2")
  target_sources(eeball_cnn PRIVATE src/Level_sse42.cpp)
  set_source_files_properties(src/Level_sse42.cpp PROPERTIES COMPILE_OPTIONS "${EEBALL_CNN_SSE42_FLAGS};${EEBALL_CNN_OPT}")
  target_compile_definitions(eeball_cnn PRIVATE EEBALL_CNN_HAVE_SSE42)
  list(APPEND EEBALL_CNN_LEVELS sse42)
endif()
if(EEBALL_CNN_MAX_LEVEL STREQUAL "avx2")
  target_sources(eeball_cnn PRIVATE src/Level_avx2.cpp)
  set_source_files_properties(src/Level_avx2.cpp PROPERTIES COMPILE_OPTIONS "${EEBALL_CNN_AVX2_FLAGS};${EEBALL_CNN_OPT}")
  target_compile_definitions(eeball_cnn PRIVATE EEBALL_CNN_HAVE_AVX2)
  list(APPEND EEBALL_CNN_LEVELS avx2)
endif()
set(EEBALL_CNN_LEVELS ${EEBALL_CNN_LEVELS} PARENT_SCOPE)
message(STATUS "CNN engine levels compiled: ${EEBALL_CNN_LEVELS} (chosen at run time)")
eeball_export(eeball_cnn cnn)

# batch inference for eeball-evaluate (the C++ engine on a file of patches)
eeball_binary(cnn_infer SOURCES tools/cnn_infer.cpp LINKS eeball_cnn eeball_framework eeball_commandline)
eeball_binary(cnn_bench SOURCES tools/cnn_bench.cpp LINKS eeball_cnn eeball_framework eeball_commandline)
target_compile_options(cnn_bench PRIVATE -O2)

# LiteRT through its C API (eeball-bench-cnn's litert_c figures): only where the ai-edge-litert wheel's
# libLiteRt.so is found, e.g. with -DCMAKE_PREFIX_PATH=<.venv site-packages>; no headers needed
set(_eeball_litert_hints)
foreach(_p IN LISTS CMAKE_PREFIX_PATH)
  list(APPEND _eeball_litert_hints "${_p}/ai_edge_litert")
endforeach()
find_library(EEBALL_LITERT_LIBRARY NAMES LiteRt HINTS ${_eeball_litert_hints} NO_DEFAULT_PATH)
if(EEBALL_LITERT_LIBRARY)
  message(STATUS "LiteRT C API found: ${EEBALL_LITERT_LIBRARY} (building litert_bench)")
  add_executable(litert_bench tools/litert_bench.cpp)
  target_link_libraries(litert_bench PRIVATE eeball_cnn eeball_framework ${EEBALL_LITERT_LIBRARY})
  get_filename_component(_eeball_litert_dir "${EEBALL_LITERT_LIBRARY}" DIRECTORY)
  set_target_properties(litert_bench PROPERTIES BUILD_RPATH "${_eeball_litert_dir}")
  target_compile_options(litert_bench PRIVATE -O2)
else()
  message(STATUS "LiteRT C API (libLiteRt.so) not found: litert_bench not built")
endif()
