#pragma once
// How long each module took in the current frame; filled by the ModuleManager.
#include <cstdint>
#include <string>
#include <vector>

struct FrameTiming
{
  std::vector<std::string> moduleNames;  ///< execution order
  std::vector<double> moduleMicros;      ///< same order
  double totalMicros = 0.0;
};
