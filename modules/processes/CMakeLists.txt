# One main() per process. Module libraries are linked whole so that every
# MAKE_MODULE registration is kept by the linker.
add_library(eeball_process_common STATIC ProcessMain.cpp FilterProcess.cpp)
target_include_directories(eeball_process_common PUBLIC ${CMAKE_SOURCE_DIR}/modules)
target_link_libraries(eeball_process_common PUBLIC eeball_framework spl_messages lcm)

add_executable(perception perception.cpp)
target_link_libraries(perception PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,eeball_infrastructure>" eeball_process_common)
if(TARGET eeball_perception)
  target_link_libraries(perception PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,eeball_perception>")
endif()

add_executable(localization localization.cpp)
target_link_libraries(localization PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,eeball_modeling>" eeball_infrastructure eeball_process_common)

add_executable(behaviour behaviour.cpp)
target_link_libraries(behaviour PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,eeball_behaviour>" eeball_infrastructure eeball_process_common)
