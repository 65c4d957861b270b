# Colour conversions between the camera's YUYV and RGB/BGR/grey (one implementation for
# the ImageReceiver, the patch extraction, extract_candidates and the tests).
add_library(eeball_image_conversion STATIC YuyvConversion.cpp)
target_include_directories(eeball_image_conversion PUBLIC ${CMAKE_SOURCE_DIR}/modules)
target_link_libraries(eeball_image_conversion PUBLIC ${OpenCV_LIBS})
set_target_properties(eeball_image_conversion PROPERTIES POSITION_INDEPENDENT_CODE ON)
