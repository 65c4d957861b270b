// eeball.native: the CNN engine (eeball::cnn::BallNetwork) on numpy arrays of patches.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "Arrays.h"
#include "Bindings.h"
#include "eeball/cnn/BallNetwork.h"

namespace eeball::python
{
using namespace pybind11::literals;
namespace cnn = eeball::cnn;

namespace
{
constexpr py::ssize_t kSide = 32;
constexpr std::size_t kPatchBytes = kSide * kSide * 3;

cnn::Level levelOf(const std::string& name)
{
  cnn::Level level;
  if(!cnn::levelFromName(name, level))
    throw py::value_error("unknown CNN level '" + name + "' (scalar, sse42 or avx2)");
  if(!cnn::levelSupported(level))
    throw py::value_error("CNN level '" + name + "' is not " +
                          (cnn::levelCompiled(level) ? "supported by this CPU" : "compiled into this build"));
  return level;
}

py::array_t<std::uint8_t, py::array::c_style> patchArray(const py::handle& obj)
{
  auto a = uint8Array(obj, "patches");
  requireShape(a, {-1, kSide, kSide, 3}, "patches", "(N, 32, 32, 3)");
  return a;
}

/// Stage 1 and stage 2 of every patch (stage 2 also where the exit rejects, so that both of the
/// paper's tables can be computed), as cnn_infer writes them.
py::tuple infer(const cnn::BallNetwork& net, const py::handle& obj)
{
  const auto patches = patchArray(obj);
  const py::ssize_t n = patches.shape(0);
  py::array_t<float> exitConf(n), confidence(n), centre({n, py::ssize_t(2)});
  const std::uint8_t* in = patches.data();
  float* e = exitConf.mutable_data();
  float* c = confidence.mutable_data();
  float* xy = centre.mutable_data();
  {
    py::gil_scoped_release release;
    cnn::Scratch scratch;
    for(py::ssize_t i = 0; i < n; ++i)
    {
      e[i] = net.stage1(in + std::size_t(i) * kPatchBytes, scratch);
      const cnn::Result r = net.stage2(scratch);
      c[i] = r.confidence;
      xy[2 * i] = r.x;
      xy[2 * i + 1] = r.y;
    }
  }
  return py::make_tuple(exitConf, confidence, centre);
}

/// The full CNN (no exit head) of every patch: confidence (N,), centre (N, 2).
py::tuple full(const cnn::BallNetwork& net, const py::handle& obj)
{
  const auto patches = patchArray(obj);
  const py::ssize_t n = patches.shape(0);
  py::array_t<float> confidence(n), centre({n, py::ssize_t(2)});
  const std::uint8_t* in = patches.data();
  float* c = confidence.mutable_data();
  float* xy = centre.mutable_data();
  {
    py::gil_scoped_release release;
    cnn::Scratch scratch;
    for(py::ssize_t i = 0; i < n; ++i)
    {
      const cnn::Result r = net.full(in + std::size_t(i) * kPatchBytes, scratch);
      c[i] = r.confidence;
      xy[2 * i] = r.x;
      xy[2 * i + 1] = r.y;
    }
  }
  return py::make_tuple(confidence, centre);
}

/// Mean microseconds per patch of stage 1, stage 2 and the full pass, the median of `repeat`
/// passes over the patches (cnn_infer --repeat's figures, measured the same way).
py::dict timeStages(const cnn::BallNetwork& net, const py::handle& obj, int repeat)
{
  if(repeat < 1)
    throw py::value_error("repeat must be >= 1, got " + std::to_string(repeat));
  const auto patches = patchArray(obj);
  const std::size_t n = static_cast<std::size_t>(patches.shape(0));
  const std::uint8_t* in = patches.data();
  std::vector<double> pass1, pass2, passFull;
  {
    py::gil_scoped_release release;
    using clk = std::chrono::steady_clock;
    cnn::Scratch scratch;
    volatile float sink = 0.f;
    for(int k = 0; k < repeat && n > 0; ++k)
    {
      double t1 = 0, t2 = 0;
      for(std::size_t i = 0; i < n; ++i)
      {
        const auto a = clk::now();
        sink = sink + net.stage1(in + i * kPatchBytes, scratch);
        const auto b = clk::now();
        sink = sink + net.stage2(scratch).confidence;
        const auto c = clk::now();
        t1 += std::chrono::duration<double, std::micro>(b - a).count();
        t2 += std::chrono::duration<double, std::micro>(c - b).count();
      }
      const auto a = clk::now();
      for(std::size_t i = 0; i < n; ++i)
        sink = sink + net.full(in + i * kPatchBytes, scratch).confidence;
      const double tf = std::chrono::duration<double, std::micro>(clk::now() - a).count();
      pass1.push_back(t1 / n);
      pass2.push_back(t2 / n);
      passFull.push_back(tf / n);
    }
  }
  auto median = [](std::vector<double> v) {  // the median pass (lower middle), never the fastest
    if(v.empty())
      return 0.0;
    std::sort(v.begin(), v.end());
    return v[(v.size() - 1) / 2];
  };
  return py::dict("n"_a = n, "level"_a = cnn::levelName(net.level()), "exit_threshold"_a = net.exitThreshold(),
                  "accept_threshold"_a = net.acceptThreshold(), "stage1_us"_a = median(pass1),
                  "stage2_us"_a = median(pass2), "full_us"_a = median(passFull), "repeat"_a = repeat);
}
} // namespace

void bindCnn(py::module_& m)
{
  static py::exception<cnn::ModelError> modelError(m, "ModelError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try
    {
      if(p)
        std::rethrow_exception(p);
    }
    catch(const cnn::ModelError& e)
    {
      py::set_error(modelError, e.what());
    }
  });

  m.def("cnn_levels", [] {
    std::vector<std::string> out;
    for(cnn::Level l : {cnn::Level::scalar, cnn::Level::sse42, cnn::Level::avx2})
      if(cnn::levelSupported(l))
        out.push_back(cnn::levelName(l));
    return out;
  }, "The CNN levels this build has and this CPU runs, lowest first.");
  m.def("best_cnn_level", [] { return std::string(cnn::levelName(cnn::bestAvailableLevel())); },
        "The level BallNetwork runs by default (the highest supported).");

  py::class_<cnn::BallNetwork>(m, "BallNetwork",
                               "The early-exit ball CNN (C++ engine): stage 1 (features + exit confidence), "
                               "stage 2 (confidence, centre).")
      .def(py::init([](const std::string& stage1, const std::string& stage2, std::optional<std::string> level) {
             return cnn::BallNetwork::load(stage1, stage2, level ? levelOf(*level) : cnn::bestAvailableLevel());
           }),
           "stage1"_a, "stage2"_a, "level"_a = py::none(),
           "Loads ball_stage1.eenn and ball_stage2.eenn (ModelError names the file and the problem); "
           "level: scalar, sse42 or avx2 (default: the best this CPU runs).")
      .def_property_readonly("level", [](const cnn::BallNetwork& n) { return std::string(cnn::levelName(n.level())); })
      .def_property_readonly("exit_threshold", &cnn::BallNetwork::exitThreshold,
                             "stage 1 rejects a patch whose exit confidence is below this")
      .def_property_readonly("accept_threshold", &cnn::BallNetwork::acceptThreshold,
                             "a ball when the stage-2 confidence is at least this")
      .def("with_level", [](const cnn::BallNetwork& n, const std::string& level) { return n.withLevel(levelOf(level)); },
           "level"_a, "The same weights at another level.")
      .def("infer", &infer, "patches"_a,
           "uint8 patches (N, 32, 32, 3) RGB -> (exit confidence (N,), confidence (N,), centre (N, 2) in patch px); "
           "stage 2 runs on every patch, also where the exit rejects.")
      .def("full", &full, "patches"_a, "The full CNN without the exit head: (confidence (N,), centre (N, 2)).")
      .def("time_stages", &timeStages, "patches"_a, "repeat"_a = 1,
           "Mean microseconds per patch of stage1, stage2 and full: the median of `repeat` passes.");
}
} // namespace eeball::python
