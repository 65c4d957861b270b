# One main() per process. Module libraries are linked whole so that every
# MAKE_MODULE registration is kept by the linker.
add_executable(perception perception.cpp)
target_link_libraries(perception PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,eeball_infrastructure>")
target_link_libraries(perception PRIVATE eeball_framework)
if(TARGET eeball_perception)
  target_link_libraries(perception PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,eeball_perception>")
endif()
