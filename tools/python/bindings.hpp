// The binding functions of the module's translation units.
#pragma once

#include <pybind11/pybind11.h>

namespace grft::py {
/// Everything but the parameter set (module.cpp): one function per file.
void BindAll(pybind11::module_& m);
void BindLift(pybind11::module_& m);
void BindRft(pybind11::module_& m);
void BindDem(pybind11::module_& m);
void BindFit(pybind11::module_& m);
void BindRft3d(pybind11::module_& m);
void BindBench(pybind11::module_& m);
}  // namespace grft::py
