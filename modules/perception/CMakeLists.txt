# Perception: scan-line ball candidates and patch extraction (issue 4).
#
#  eeball_perception_core   the algorithms as plain classes (no framework)
#  eeball_perception        the framework modules (link with WHOLE_ARCHIVE: MAKE_MODULE registers statically)
#  extract_candidates       the dataset builder's and the evaluation's front end

add_library(eeball_perception_core STATIC
  geometry/CameraGeometry.cpp
  FieldColorEstimator.cpp
  ScanLineScanner.cpp
  FieldBoundaryDetector.cpp
  BallCandidateDetector.cpp
  PatchExtractor.cpp
  CandidatePipeline.cpp)
target_include_directories(eeball_perception_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(eeball_perception_core PUBLIC eeball_image_conversion ${OpenCV_LIBS} Eigen3::Eigen)
set_target_properties(eeball_perception_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The module wrappers need the framework (modules/framework/Module.h, target eeball_framework).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/../framework/Module.h)
  add_library(eeball_perception STATIC
    FieldColorProvider.cpp
    ScanLinesProvider.cpp
    FieldBoundaryProvider.cpp
    BallCandidateProvider.cpp
    BallPatchProvider.cpp
    EarlyExitBallDetector.cpp)
  target_include_directories(eeball_perception PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(eeball_perception PUBLIC eeball_perception_core eeball_framework eeball_cnn ${OpenCV_LIBS} Eigen3::Eigen)

  # runs the modules themselves through the framework's ModuleManager
  add_executable(extract_candidates tools/ExtractCandidates.cpp)
  target_link_libraries(extract_candidates PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,eeball_perception>"
                        eeball_framework ${OpenCV_LIBS} Eigen3::Eigen)
endif()
