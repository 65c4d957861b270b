# ctest: plain executables that return non-zero on failure (no gtest), and
# integration scripts (Python over LCM) run in their own network namespace.
# eeball_expect_exit(NAME CODE REGEX COMMAND...): a test that passes when COMMAND exits with exactly
# CODE (a crash does not) and its output matches REGEX: negative tests (test harness, usage errors).
set(EEBALL_EXPECT_EXIT_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/common/expect_exit.cmake)
function(eeball_expect_exit name code regex)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DEXPECT_EXIT=${code} "-DEXPECT_OUTPUT=${regex}"
                                -P ${EEBALL_EXPECT_EXIT_SCRIPT} -- ${ARGN})
endfunction()
foreach(d framework infrastructure messages kinematics perception cnn modeling behaviour camera ros2 integration common)
  add_subdirectory(${d})
endforeach()

# A build without the AVX2 level (the NAO's, cmake/nao-v6.cmake) must not contain AVX anywhere.
find_program(EEBALL_OBJDUMP objdump REQUIRED)
if(NOT EEBALL_CNN_MAX_LEVEL STREQUAL "avx2")
  add_test(NAME build.no_avx COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_no_avx_binaries.sh ${EEBALL_OBJDUMP}
                                     ${CMAKE_BINARY_DIR})
  # Its negative control, with this build's flags (also the sanitizer ones where set): the same check
  # on a folder laid out like a build, holding one program with AVX2 code (avx_probe, outside bin/),
  # must name that program.
  set(probe_dir ${CMAKE_CURRENT_BINARY_DIR}/avx_probe)
  file(MAKE_DIRECTORY ${probe_dir}/src)
  add_executable(avx_probe avx_probe.cpp)
  target_compile_options(avx_probe PRIVATE -mavx2)
  set_target_properties(avx_probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${probe_dir}/bin)
  add_test(NAME build.no_avx.detects_avx COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_no_avx_binaries.sh ${EEBALL_OBJDUMP}
                                                 ${probe_dir})
  set_tests_properties(build.no_avx.detects_avx PROPERTIES PASS_REGULAR_EXPRESSION "bin/avx_probe: AVX instructions")
endif()

# Every installed program answers --help with its usage and exit code 0.
foreach(program perception localization behaviour cnn_infer cnn_bench extract_candidates camera_matrix camera frame_bench run_perception)
  add_test(NAME help.${program} COMMAND ${program} --help)
  set_tests_properties(help.${program} PROPERTIES PASS_REGULAR_EXPRESSION "usage: ${program}")
endforeach()

# A bad --realtime-priority is refused before anything is loaded or subscribed (exit 2, named).
add_test(NAME process.perception.bad_realtime_priority COMMAND perception --realtime-priority 7x --print-graph)
set_tests_properties(process.perception.bad_realtime_priority PROPERTIES
                     PASS_REGULAR_EXPRESSION "--realtime-priority must be 0..99, not '7x'")
