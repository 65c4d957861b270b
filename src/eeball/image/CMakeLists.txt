# Colour conversions between the camera's YUYV or NV12 and RGB/BGR/grey (one implementation for
# the ImageReceiver, the patch extraction, extract_candidates and the tests).
add_library(eeball_image STATIC YuyvConversion.cpp Nv12Conversion.cpp)
target_link_libraries(eeball_image PUBLIC ${OpenCV_LIBS})
eeball_export(eeball_image image)
