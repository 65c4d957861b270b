add_executable(message_roundtrip message_roundtrip.cpp)
target_link_libraries(message_roundtrip PRIVATE eeball_messages)
if(Java_FOUND)
  add_jar(fingerprints_jar SOURCES Fingerprints.java INCLUDE_JARS spl_types_jar ${LCM_JAR}
          OUTPUT_NAME fingerprints OUTPUT_DIR ${CMAKE_BINARY_DIR}/test)
endif()
