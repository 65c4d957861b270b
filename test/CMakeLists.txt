# ctest: plain executables that return non-zero on failure (no gtest), and
# integration scripts (Python over LCM) run in their own network namespace.
# eeball_expect_exit(NAME CODE REGEX COMMAND...): a test that passes when COMMAND exits with exactly
# CODE (a crash does not) and its output matches REGEX: negative tests (test harness, usage errors).
set(EEBALL_EXPECT_EXIT_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/common/expect_exit.cmake)
function(eeball_expect_exit name code regex)
  # the command is one of the project's programs: in a cross build it runs under the emulator (empty otherwise)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DEXPECT_EXIT=${code} "-DEXPECT_OUTPUT=${regex}"
                                -P ${EEBALL_EXPECT_EXIT_SCRIPT} -- ${CMAKE_CROSSCOMPILING_EMULATOR} ${ARGN})
endfunction()
foreach(d framework infrastructure messages kinematics perception cnn modeling behaviour camera ros2 integration common)
  add_subdirectory(${d})
endforeach()

# A build without the AVX2 level (the NAO's, cmake/nao-v6.cmake) must not contain AVX anywhere.
find_program(EEBALL_OBJDUMP objdump REQUIRED)
if(EEBALL_TARGET_AARCH64)
  # An AArch64 build (cmake/aarch64-linux-gnu.cmake): every program and library of the project is an
  # AArch64 ELF; the negative control names a build machine's program (cmake itself) in a folder laid
  # out like a build.
  find_program(EEBALL_READELF NAMES readelf ${EEBALL_AARCH64_TRIPLE}-readelf REQUIRED)
  set(host_dir ${CMAKE_CURRENT_BINARY_DIR}/host_probe)
  file(MAKE_DIRECTORY ${host_dir}/bin ${host_dir}/src)
  file(COPY ${CMAKE_COMMAND} DESTINATION ${host_dir}/bin)
  add_test(NAME build.aarch64_elf COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_elf_machine.sh ${EEBALL_READELF} AArch64
                                          ${CMAKE_BINARY_DIR})
  add_test(NAME build.aarch64_elf.detects_other COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_elf_machine.sh
                                                        ${EEBALL_READELF} AArch64 ${host_dir} 1)
  set_tests_properties(build.aarch64_elf.detects_other PROPERTIES PASS_REGULAR_EXPRESSION "bin/cmake: not an AArch64 ELF")
elseif(NOT EEBALL_CNN_MAX_LEVEL STREQUAL "avx2")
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

# Every installed program answers --help with its usage and exit code 0, and refuses a bad command
# line with one style (src/eeball/commandline): "PROGRAM: what is wrong", exit code 2.
foreach(program perception localization behaviour cnn_infer cnn_bench extract_candidates camera_matrix camera frame_bench run_perception)
  eeball_expect_exit(help.${program} 0 "usage: ${program} " $<TARGET_FILE:${program}> --help)
endforeach()
set(_eeball_usage_args_cnn_infer a.eenn b.eenn p.u8 o.f32)
set(_eeball_usage_args_camera_matrix --state s.json)
set(_eeball_usage_args_camera --folder .)
set(_eeball_usage_args_run_perception --sim .)
foreach(program perception localization behaviour cnn_infer cnn_bench extract_candidates camera_matrix camera frame_bench run_perception)
  eeball_expect_exit(usage.${program}.unknown_option 2
                     "${program}: unknown argument '--no-such-option'.*\\(${program} --help lists the options\\)"
                     $<TARGET_FILE:${program}> ${_eeball_usage_args_${program}} --no-such-option)
endforeach()
eeball_expect_exit(usage.cnn_infer.missing_argument 2 "cnn_infer: out is required" $<TARGET_FILE:cnn_infer> a b c)
eeball_expect_exit(usage.cnn_infer.level 2 "cnn_infer: --level must be a CNN level \\(scalar, sse42, avx2, neon\\), got 'mmx'"
                   $<TARGET_FILE:cnn_infer> a b c d --level mmx)
eeball_expect_exit(usage.cnn_bench.range 2 "cnn_bench: --measurements needs an integer in \\[1, 100000000\\], got '0'"
                   $<TARGET_FILE:cnn_bench> --measurements 0)
eeball_expect_exit(usage.frame_bench.cache 2 "frame_bench: --cache must be cold or warm, got 'hot'"
                   $<TARGET_FILE:frame_bench> --sim . --cache hot)
eeball_expect_exit(usage.extract_candidates.one_source 2 "extract_candidates: give exactly one of --sim and --coco"
                   $<TARGET_FILE:extract_candidates>)
eeball_expect_exit(usage.camera_matrix.missing_value 2 "camera_matrix: --state needs a value" $<TARGET_FILE:camera_matrix> --state)
eeball_expect_exit(usage.localization.unknown_robot 2 "localization: unknown robot 'no-such-robot'"
                   $<TARGET_FILE:localization> --robot no-such-robot --print-graph)

# A bad --realtime-priority is refused before anything is loaded or subscribed (exit 2, named).
eeball_expect_exit(process.perception.bad_realtime_priority 2 "--realtime-priority needs an integer in \\[0, 99\\], got '7x'"
                   $<TARGET_FILE:perception> --realtime-priority 7x --print-graph)
eeball_expect_exit(process.perception.bad_max_frames 2 "--max-frames needs an integer in \\[1, "
                   $<TARGET_FILE:perception> --max-frames 0 --print-graph)
