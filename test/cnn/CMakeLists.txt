# CNN engine tests (plain executables, no gtest). The parity tests read the exported model and
# Keras test vectors from config/models/ (scripts/make_random_model.py or scripts/export_model.py).
set(CNN_MODELS ${CMAKE_SOURCE_DIR}/config/models)

add_executable(cnn_parity_test cnn_parity_test.cpp)
target_link_libraries(cnn_parity_test PRIVATE eeball_cnn)
foreach(level ${EEBALL_CNN_LEVELS})
  add_test(NAME cnn.parity.${level}
           COMMAND cnn_parity_test ${level} ${CNN_MODELS}/ball_stage1.eenn ${CNN_MODELS}/ball_stage2.eenn
                   ${CNN_MODELS}/test_vectors.bin)
  set_tests_properties(cnn.parity.${level} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()
