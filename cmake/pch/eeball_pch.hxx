// Precompiled for every C++ target of the project (cmake/EeballPch.cmake): the third-party and
// standard headers that most translation units include and that cost most of their compile time
// (OpenCV, Eigen, toml++, nlohmann::json: 2-5 s of parsing each per translation unit).
// Only headers whose content does not depend on the project's own macros belong here.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <toml++/toml.h>
