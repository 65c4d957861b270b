add_executable(framework_test framework_test.cpp)
target_link_libraries(framework_test PRIVATE eeball_framework)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)
target_compile_definitions(framework_test PRIVATE TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
foreach(c order cycle missing_provider unknown_module unknown_representation duplicate_provider parameters external
          extends robot_and_location)
  add_test(NAME framework.${c} COMMAND framework_test ${c})
endforeach()
