# The ROS 2 bridge (docs/ros2.md). eeball_ros2: CDR decoding, the transform tree and the image
# conversion, without DDS (tests and fuzzers use it); ros2_bridge: that over Cyclone DDS;
# ros2_cdr_pipe: a ROS 2 peer on Fast DDS (the other implementation) for the bag player, the
# demo and the cross-implementation tests.
add_library(eeball_ros2 STATIC Cdr.cpp RosMessages.cpp TfBuffer.cpp ImageConversion.cpp BridgeConfig.cpp
                               BridgeInputs.cpp)
target_link_libraries(eeball_ros2 PUBLIC eeball_framework eeball_messages Eigen3::Eigen)
eeball_export(eeball_ros2 ros2)

if(EEBALL_ROS2)
  # the ROS 2 types on DDS, compiled by Cyclone's idlc (no type information, as ROS 2's own
  # Cyclone layer: endpoints match by topic and type name)
  set(idl_names builtin_interfaces std_msgs geometry_msgs sensor_msgs tf2_msgs diagnostic_msgs eeball_msgs)
  set(idl_dir ${CMAKE_CURRENT_SOURCE_DIR}/idl)
  set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/idl)
  file(MAKE_DIRECTORY ${gen_dir})
  set(idl_sources)
  foreach(n ${idl_names})
    add_custom_command(OUTPUT ${gen_dir}/${n}.c ${gen_dir}/${n}.h
      COMMAND ${EEBALL_IDLC} -t -I ${idl_dir} -o ${gen_dir} ${idl_dir}/${n}.idl
      DEPENDS ${idl_dir}/${n}.idl
      COMMENT "idlc ${n}.idl" VERBATIM)
    list(APPEND idl_sources ${gen_dir}/${n}.c)
  endforeach()
  file(GLOB idl_files CONFIGURE_DEPENDS ${idl_dir}/*.idl)
  set_source_files_properties(${idl_sources} PROPERTIES OBJECT_DEPENDS "${idl_files}")
  add_library(eeball_ros2_dds_types STATIC ${idl_sources})
  target_include_directories(eeball_ros2_dds_types PUBLIC ${gen_dir})
  target_link_libraries(eeball_ros2_dds_types PUBLIC CycloneDDS::ddsc)
  target_compile_options(eeball_ros2_dds_types PRIVATE -w)  # generated code

  eeball_binary(ros2_bridge SOURCES ros2_bridge.cpp
                LINKS eeball_ros2 eeball_ros2_dds_types eeball_infrastructure eeball_commandline lcm Threads::Threads)
endif()

if(EEBALL_ROS2_FASTDDS)
  eeball_binary(ros2_cdr_pipe SOURCES fastdds/ros2_cdr_pipe.cpp LINKS eeball_ros2 eeball_commandline fastrtps Threads::Threads)
endif()
