# Perception: the camera matrix from the robot state (CameraMatrixProvider), field colour, scan
# lines, field boundary, ball candidates, patches and the early-exit ball detector.
#
#  eeball::perception_core   the algorithms as plain classes (no framework)
#  eeball::perception        the framework modules (registered when linked, see EeballTargets.cmake)
#  extract_candidates        the dataset builder's and the evaluation's front end
#  frame_bench               the whole graph per frame (image_t in, as the process), docs/frame-cost.md
#  run_perception            the candidate graph + EarlyExitBallDetector on simulator frames (eeball-evaluate-frames)

add_library(eeball_perception_core STATIC
  geometry/CameraGeometry.cpp
  FieldColorEstimator.cpp
  ScanLineScanner.cpp
  FieldBoundaryDetector.cpp
  BallCandidateDetector.cpp
  PatchExtractor.cpp
  PatchKernels.cpp
  CandidatePipeline.cpp)
target_link_libraries(eeball_perception_core PUBLIC eeball_image eeball_representations ${OpenCV_LIBS} Eigen3::Eigen)
eeball_export(eeball_perception_core perception_core)
if(EEBALL_TARGET_AARCH64)
  target_sources(eeball_perception_core PRIVATE PatchKernelsNeon.cpp)  # the patch kernels' neon set
endif()
# PatchExtractor::extractBox gets an AVX2 clone (chosen at load time) only where the build has the AVX2 level
if(EEBALL_CNN_MAX_LEVEL STREQUAL "avx2")
  target_compile_definitions(eeball_perception_core PRIVATE EEBALL_PATCH_AVX2_CLONE=1)
endif()

eeball_module_library(perception
  SOURCES CameraMatrixProvider.cpp FieldColorProvider.cpp ScanLinesProvider.cpp FieldBoundaryProvider.cpp
          BallCandidateProvider.cpp BallPatchProvider.cpp EarlyExitBallDetector.cpp BallPredictionProvider.cpp
  LINKS eeball_representations eeball_perception_core eeball_kinematics eeball_cnn ${OpenCV_LIBS} Eigen3::Eigen)

# the simulator's frames.jsonl reader the three tools share, compiled once (an object library)
add_library(eeball_sim_frames OBJECT tools/SimFrames.cpp)
target_link_libraries(eeball_sim_frames PUBLIC eeball_representations eeball_image ${OpenCV_LIBS})
target_include_directories(eeball_sim_frames PUBLIC ${PROJECT_SOURCE_DIR}/src)

# runs the modules themselves through the framework's ModuleManager
eeball_binary(extract_candidates SOURCES tools/ExtractCandidates.cpp LINKS eeball_sim_frames eeball_perception eeball_commandline ${OpenCV_LIBS})
eeball_binary(run_perception SOURCES tools/RunPerception.cpp LINKS eeball_sim_frames eeball_perception eeball_modeling eeball_commandline ${OpenCV_LIBS})
# the perception process's graph from the raw image_t bytes, per frame and module (eeball-bench-frame)
eeball_binary(frame_bench SOURCES tools/FrameBench.cpp LINKS eeball_sim_frames eeball_infrastructure eeball_perception eeball_process eeball_commandline ${OpenCV_LIBS})
