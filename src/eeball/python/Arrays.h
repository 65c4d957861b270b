#pragma once
// Checks of the numpy arrays the bindings take: a wrong dtype, shape or layout is a Python
// TypeError/ValueError that names the argument and what it got, never a crash or a silent cast.
#include <cstdint>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

namespace eeball::python
{
namespace py = pybind11;

inline std::string shapeText(const py::array& a)
{
  std::string s = "(";
  for(py::ssize_t i = 0; i < a.ndim(); ++i)
    s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

/// `a` as a C-contiguous uint8 array (a copy only where `a` is not contiguous); TypeError for
/// another dtype (no silent cast from float or int64).
inline py::array_t<std::uint8_t, py::array::c_style> uint8Array(const py::handle& obj, const char* what)
{
  if(!py::isinstance<py::array>(obj))
    throw py::type_error(std::string(what) + ": expected a numpy array of dtype uint8, got " +
                         std::string(py::str(py::type::handle_of(obj).attr("__name__"))));
  const py::array a = py::reinterpret_borrow<py::array>(obj);
  if(!a.dtype().is(py::dtype::of<std::uint8_t>()))
    throw py::type_error(std::string(what) + ": expected dtype uint8, got " + std::string(py::str(a.dtype())));
  return py::array_t<std::uint8_t, py::array::c_style>::ensure(a);
}

/// `obj` as a C-contiguous float64 array (ints and float32 converted: these are coordinates, not pixels).
inline py::array_t<double, py::array::c_style> doubleArray(const py::handle& obj, const char* what)
{
  py::array a = py::array::ensure(obj);
  if(!a)
    throw py::type_error(std::string(what) + ": expected an array of numbers");
  if(a.dtype().kind() != 'f' && a.dtype().kind() != 'i' && a.dtype().kind() != 'u')
    throw py::type_error(std::string(what) + ": expected numbers, got dtype " + std::string(py::str(a.dtype())));
  return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
}

/// ValueError unless `a` has exactly this shape (-1: any length).
inline void requireShape(const py::array& a, const std::vector<py::ssize_t>& shape, const char* what,
                         const char* expected)
{
  bool ok = a.ndim() == static_cast<py::ssize_t>(shape.size());
  for(std::size_t i = 0; ok && i < shape.size(); ++i)
    ok = shape[i] < 0 || a.shape(static_cast<py::ssize_t>(i)) == shape[i];
  if(!ok)
    throw py::value_error(std::string(what) + ": expected shape " + expected + ", got " + shapeText(a));
}
} // namespace eeball::python
