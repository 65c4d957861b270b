# Python integration tests against the built binaries. Those that use LCM over
# udpm run inside their own network namespace (in_netns.sh).
set(EEBALL_PYTHON ${CMAKE_SOURCE_DIR}/.venv/bin/python)
set(NETNS ${CMAKE_CURRENT_SOURCE_DIR}/in_netns.sh)

function(eeball_pytest name file)
  cmake_parse_arguments(T "NETNS" "" "" ${ARGN})
  set(cmd ${EEBALL_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/${file})
  if(T_NETNS)
    set(cmd ${NETNS} ${cmd})
  endif()
  add_test(NAME ${name} COMMAND ${cmd} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "EEBALL_BUILD_DIR=${CMAKE_BINARY_DIR}")
endfunction()

eeball_pytest(messages.cpp_python_java_roundtrip test_messages.py)
eeball_pytest(perception.process_counters test_perception_process.py NETNS)
eeball_pytest(faults test_faults.py NETNS)
eeball_pytest(stack.e2e_and_replay test_stack.py NETNS)
set_tests_properties(stack.e2e_and_replay PROPERTIES TIMEOUT 600)
eeball_pytest(perception.startup_errors test_startup_errors.py NETNS)
eeball_pytest(viewer.live_stack test_viewer.py NETNS)
