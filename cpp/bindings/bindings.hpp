// Registration functions of the bogie._core submodules; module.cpp only wires them.
#pragma once

#include <pybind11/pybind11.h>

void bind_parameters(pybind11::module_& m);
void bind_model(pybind11::module_& m);
void bind_stability(pybind11::module_& m);
void bind_delay(pybind11::module_& m);
void bind_nonlinear(pybind11::module_& m);
