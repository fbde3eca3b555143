// Registration functions of the bogie._core submodules; module.cpp only wires them. Each takes the
// submodule it fills: bind_parameters, bind_model and bind_stability fill _core.linear.
#pragma once

#include <utility>
#include <vector>

#include <pybind11/pybind11.h>

#include "bogie/case_batch.hpp"
#include "bogie/model.hpp"
#include "bogie/parameters.hpp"

void bind_parameters(pybind11::module_& m);
void bind_model(pybind11::module_& m);
void bind_stability(pybind11::module_& m);
void bind_delay(pybind11::module_& m);
void bind_sensitivity(pybind11::module_& m);          // _core.linear
void bind_delayed_sensitivity(pybind11::module_& m);  // _core.delay
void bind_nonlinear(pybind11::module_& m);
void bind_design(pybind11::module_& m);  // _core.design

// A batch from the Python arguments; no gains (an empty array) is the open loop, 0 x 4.
inline bogie::CaseBatch make_batch(std::vector<bogie::BogieParameters> params, Eigen::VectorXd speeds,
                                   Eigen::MatrixXd gains, bogie::Configuration config) {
    if (gains.size() == 0) gains.resize(0, 4);
    return bogie::CaseBatch{std::move(params), std::move(speeds), std::move(gains), config};
}
