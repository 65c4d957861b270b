# The test harness (Check.h) fails what cannot pass: an unknown case name (exit 2), a case that ran
# no check, a failed check and an exception (exit 1). Each expectation is an exact exit code (a
# crash or another failure does not pass), checked by expect_exit.cmake.
add_executable(harness_test harness_test.cpp)

eeball_expect_exit(harness.passes 0 "passes: 1 checks, 0 failed" $<TARGET_FILE:harness_test> passes)
eeball_expect_exit(harness.check_fails 1 "FAILED: 1 \\+ 1 == 3" $<TARGET_FILE:harness_test> check_fails)
eeball_expect_exit(harness.no_check 1 "no_check: ran no check" $<TARGET_FILE:harness_test> no_check)
eeball_expect_exit(harness.throws 1 "throws: unexpected exception: thrown on purpose" $<TARGET_FILE:harness_test> throws)
eeball_expect_exit(harness.unknown_case 2 "unknown case 'no_such_case'; cases: passes check_fails no_check throws"
                   $<TARGET_FILE:harness_test> no_such_case)
eeball_expect_exit(harness.all_cases_fail_together 1 "ran no check" $<TARGET_FILE:harness_test>)
# the project's test programs through the same harness: an unknown case name is refused, not passed
foreach(program perception_detector_test perception_geometry_test camera_process_test framework_test kinematics_test)
  eeball_expect_exit(harness.unknown_case.${program} 2 "unknown case 'no_such_case'" $<TARGET_FILE:${program}>
                     no_such_case)
endforeach()
eeball_expect_exit(harness.unknown_case.ros2_test 2 "unknown case 'no_such_case'" $<TARGET_FILE:ros2_test> no_such_case)
