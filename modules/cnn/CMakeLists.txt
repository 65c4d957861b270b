# The CNN inference engine (docs/cnn.md, MODEL_FORMAT.md).
# Levels compiled in follow EEBALL_SIMD_RESOLVED: scalar < sse42 < avx2 (each includes the lower
# ones); at run time BallNetwork picks the best level the CPU supports.
set(EEBALL_CNN_SSE42_FLAGS -march=silvermont -mtune=silvermont CACHE STRING "Flags of the SSE4.2 level (NAO V6 Atom)")
# -mtune only schedules (the code runs on any AVX2+FMA CPU); tuned for this project's machines (Sapphire
# Rapids): the full pass 1.4 % faster than with the generic tuning (docs/cnn.md)
set(EEBALL_CNN_AVX2_FLAGS -mavx2 -mfma -mtune=sapphirerapids CACHE STRING "Flags of the AVX2 level")

add_library(eeball_cnn STATIC src/BallNetwork.cpp src/ModelFile.cpp src/Reference.cpp src/TestVectors.cpp)
target_include_directories(eeball_cnn PUBLIC ${CMAKE_SOURCE_DIR}/modules)
target_compile_options(eeball_cnn PRIVATE -O3)

set(EEBALL_CNN_LEVELS scalar)
if(EEBALL_SIMD_RESOLVED STREQUAL "sse42" OR EEBALL_SIMD_RESOLVED STREQUAL "avx2")
  target_sources(eeball_cnn PRIVATE src/Level_sse42.cpp)
  set_source_files_properties(src/Level_sse42.cpp PROPERTIES COMPILE_OPTIONS "${EEBALL_CNN_SSE42_FLAGS};-O3")
  target_compile_definitions(eeball_cnn PUBLIC EEBALL_CNN_HAVE_SSE42)
  list(APPEND EEBALL_CNN_LEVELS sse42)
endif()
if(EEBALL_SIMD_RESOLVED STREQUAL "avx2")
  target_sources(eeball_cnn PRIVATE src/Level_avx2.cpp)
  set_source_files_properties(src/Level_avx2.cpp PROPERTIES COMPILE_OPTIONS "${EEBALL_CNN_AVX2_FLAGS};-O3")
  target_compile_definitions(eeball_cnn PUBLIC EEBALL_CNN_HAVE_AVX2)
  list(APPEND EEBALL_CNN_LEVELS avx2)
endif()
set(EEBALL_CNN_LEVELS ${EEBALL_CNN_LEVELS} PARENT_SCOPE)
message(STATUS "CNN engine levels: ${EEBALL_CNN_LEVELS}")

# batch inference for scripts/evaluate.py (the C++ engine on a file of patches)
add_executable(cnn_infer tools/cnn_infer.cpp)
target_link_libraries(cnn_infer PRIVATE eeball_cnn)

add_executable(cnn_bench tools/cnn_bench.cpp)
target_link_libraries(cnn_bench PRIVATE eeball_cnn)
target_compile_options(cnn_bench PRIVATE -O2)
