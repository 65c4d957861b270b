// eeball.native._native: the C++ code of the perception stack for Python (docs/python.md).
#include <pybind11/pybind11.h>

#include "Bindings.h"

PYBIND11_MODULE(_native, m)
{
  m.doc() = "The C++ CNN engine, patch extractor, candidate stage and NAO V6 kinematics (docs/python.md)";
  eeball::python::bindCnn(m);
  eeball::python::bindPerception(m);
  eeball::python::bindKinematics(m);
}
