# ctest: plain executables that return non-zero on failure (no gtest), and
# integration scripts (Python over LCM) run in their own network namespace.
foreach(d framework infrastructure messages perception cnn modeling behaviour integration)
  add_subdirectory(${d})
endforeach()
