#pragma once
// The parts of the eeball.native extension module, one function per concern.
#include <pybind11/pybind11.h>

namespace eeball::python
{
void bindCnn(pybind11::module_& m);         ///< Cnn.cpp: BallNetwork
void bindPerception(pybind11::module_& m);  ///< Perception.cpp: Image, PatchExtractor, CandidateStage
void bindKinematics(pybind11::module_& m);  ///< Kinematics.cpp: RobotState, camera poses, the ROBOT_STATE decoder
} // namespace eeball::python
