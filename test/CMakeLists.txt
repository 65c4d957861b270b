# ctest: plain executables that return non-zero on failure (no gtest), and
# integration scripts (Python over LCM) run in their own network namespace.
foreach(d framework infrastructure messages perception cnn modeling behaviour integration)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${d}/CMakeLists.txt AND NOT d IN_LIST EEBALL_SKIP)
    add_subdirectory(${d})
  endif()
endforeach()
