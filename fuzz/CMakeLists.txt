# libFuzzer targets (configure with clang and -DEEBALL_FUZZ=ON; scripts/fuzz.sh does it).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "EEBALL_FUZZ needs clang (CXX=clang++)")
endif()
set(FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)

function(eeball_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE ${FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${FUZZ_FLAGS})
  target_link_libraries(${name} PRIVATE ${ARGN})
endfunction()

eeball_fuzzer(image_receiver_fuzz eeball_infrastructure eeball_framework)
eeball_fuzzer(config_fuzz eeball_infrastructure
              eeball_modeling eeball_behaviour eeball_framework)
eeball_fuzzer(model_loader_fuzz eeball_cnn)
target_compile_definitions(model_loader_fuzz PRIVATE EEBALL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
eeball_fuzzer(candidates_fuzz eeball_perception eeball_framework)
# the bridge's decoding compiled into the fuzzer itself, so that libFuzzer sees its coverage
eeball_fuzzer(ros2_cdr_fuzz eeball_framework eeball_messages Eigen3::Eigen)
foreach(f Cdr RosMessages TfBuffer ImageConversion BridgeConfig BridgeInputs)
  target_sources(ros2_cdr_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/src/eeball/ros2/${f}.cpp)
endforeach()
target_include_directories(ros2_cdr_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/src)
