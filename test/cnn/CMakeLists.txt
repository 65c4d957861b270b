# CNN engine tests (plain executables, no gtest). The parity tests read the exported model and
# Keras test vectors from config/models/ (eeball-make-random-model or eeball-export).
set(CNN_MODELS ${CMAKE_SOURCE_DIR}/config/models)

add_executable(cnn_parity_test cnn_parity_test.cpp)
target_link_libraries(cnn_parity_test PRIVATE eeball_cnn)
foreach(level ${EEBALL_CNN_LEVELS})
  add_test(NAME cnn.parity.${level}
           COMMAND cnn_parity_test ${level} ${CNN_MODELS}/ball_stage1.eenn ${CNN_MODELS}/ball_stage2.eenn
                   ${CNN_MODELS}/test_vectors.bin)
  set_tests_properties(cnn.parity.${level} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()

# Kernels vs the scalar reference; the level sources get the level's flags (SSE4.2: -march=silvermont),
# at -O2 except in sanitizer builds (EEBALL_SANITIZE_CODEGEN's -O1 there: ASan at -O2 took minutes per source).
if(EEBALL_SANITIZE)
  set(CNN_KERNEL_TEST_OPT ${EEBALL_SANITIZE_SIMD_OPTIONS})
else()
  set(CNN_KERNEL_TEST_OPT -O2)
endif()
set(CNN_KERNEL_TEST_SOURCES cnn_kernel_test.cpp)
if("sse42" IN_LIST EEBALL_CNN_LEVELS)
  list(APPEND CNN_KERNEL_TEST_SOURCES cnn_kernel_sse42.cpp)
  set_source_files_properties(cnn_kernel_sse42.cpp PROPERTIES COMPILE_OPTIONS "${EEBALL_CNN_SSE42_FLAGS};${CNN_KERNEL_TEST_OPT}")
endif()
if("avx2" IN_LIST EEBALL_CNN_LEVELS)
  list(APPEND CNN_KERNEL_TEST_SOURCES cnn_kernel_avx2.cpp)
  set_source_files_properties(cnn_kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS "${EEBALL_CNN_AVX2_FLAGS};${CNN_KERNEL_TEST_OPT}")
endif()
if("neon" IN_LIST EEBALL_CNN_LEVELS)
  list(APPEND CNN_KERNEL_TEST_SOURCES cnn_kernel_neon.cpp)
  set_source_files_properties(cnn_kernel_neon.cpp PROPERTIES COMPILE_OPTIONS "${EEBALL_CNN_NEON_FLAGS};${CNN_KERNEL_TEST_OPT}")
endif()
add_executable(cnn_kernel_test ${CNN_KERNEL_TEST_SOURCES})
target_link_libraries(cnn_kernel_test PRIVATE eeball_cnn)
foreach(level ${EEBALL_CNN_LEVELS})
  if(NOT level STREQUAL "scalar")
    string(TOUPPER ${level} LEVEL)
    target_compile_definitions(cnn_kernel_test PRIVATE EEBALL_CNN_HAVE_${LEVEL})
  endif()
endforeach()
foreach(level ${EEBALL_CNN_LEVELS})
  if(NOT level STREQUAL "scalar")
    add_test(NAME cnn.kernels.${level} COMMAND cnn_kernel_test ${level})
    set_tests_properties(cnn.kernels.${level} PROPERTIES SKIP_RETURN_CODE 77)
  endif()
endforeach()

add_executable(cnn_model_file_test cnn_model_file_test.cpp)
target_link_libraries(cnn_model_file_test PRIVATE eeball_cnn)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)
add_test(NAME cnn.model_file COMMAND cnn_model_file_test ${CNN_MODELS}/ball_stage1.eenn ${CNN_MODELS}/ball_stage2.eenn
                                     ${CMAKE_CURRENT_BINARY_DIR}/tmp)

add_executable(cnn_api_test cnn_api_test.cpp)
target_link_libraries(cnn_api_test PRIVATE eeball_cnn Threads::Threads)
add_test(NAME cnn.api COMMAND cnn_api_test ${CNN_MODELS}/ball_stage1.eenn ${CNN_MODELS}/ball_stage2.eenn)

# The SSE4.2 level must run on the NAO V6's Atom (Silvermont: SSE4.2, no AVX): no VEX code in it.
find_program(CNN_OBJDUMP objdump)
find_program(CNN_NM nm)
if("sse42" IN_LIST EEBALL_CNN_LEVELS AND CNN_OBJDUMP)
  add_test(NAME cnn.sse42_no_avx
           COMMAND ${CMAKE_COMMAND} -DOBJDUMP=${CNN_OBJDUMP} -DNM=${CNN_NM} "-DOBJECTS=$<TARGET_OBJECTS:eeball_cnn>"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_avx.cmake)
endif()
