#pragma once
// Python objects (dict, list, numbers, str, bool, None; numpy scalars and arrays) as nlohmann::json,
// so that the bindings hand frame records and robot states to the same C++ readers the tools use.
#include <cmath>
#include <string>

#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

namespace eeball::python
{
namespace py = pybind11;

inline nlohmann::json toJson(const py::handle& o)
{
  if(o.is_none())
    return nullptr;
  if(py::isinstance<py::bool_>(o))
    return o.cast<bool>();
  if(py::isinstance<py::int_>(o))
    return o.cast<long long>();
  if(py::isinstance<py::float_>(o))
  {
    const double v = o.cast<double>();
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);  // JSON has no NaN: as a missing value
  }
  if(py::isinstance<py::str>(o))
    return o.cast<std::string>();
  if(py::isinstance<py::dict>(o))
  {
    nlohmann::json j = nlohmann::json::object();
    for(auto item : py::reinterpret_borrow<py::dict>(o))
      j[py::str(item.first).cast<std::string>()] = toJson(item.second);
    return j;
  }
  if(py::isinstance<py::list>(o) || py::isinstance<py::tuple>(o) || py::isinstance<py::array>(o))
  {
    nlohmann::json j = nlohmann::json::array();
    const py::object seq = py::isinstance<py::array>(o) ? o.attr("tolist")() : py::reinterpret_borrow<py::object>(o);
    for(auto item : seq)
      j.push_back(toJson(item));
    return j;
  }
  if(py::hasattr(o, "item"))  // numpy scalars
    return toJson(o.attr("item")());
  throw py::type_error("cannot convert " + std::string(py::str(py::type::handle_of(o).attr("__name__"))) +
                       " to JSON");
}
} // namespace eeball::python
