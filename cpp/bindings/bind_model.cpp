#include <pybind11/eigen.h>

#include "bindings.hpp"
#include "bogie/model.hpp"

namespace py = pybind11;
using namespace bogie;

void bind_model(py::module_& m) {
    py::enum_<Configuration>(m, "Configuration")
        .value("with_oscillators", Configuration::with_oscillators)
        .value("passive", Configuration::passive);

    py::class_<SecondOrderModel>(m, "SecondOrderModel")
        .def_readonly("mass", &SecondOrderModel::mass)
        .def_readonly("suspension_stiffness", &SecondOrderModel::suspension_stiffness)
        .def_readonly("suspension_damping", &SecondOrderModel::suspension_damping)
        .def_readonly("wheel_rail_stiffness", &SecondOrderModel::wheel_rail_stiffness)
        .def_readonly("wheel_rail_damping", &SecondOrderModel::wheel_rail_damping)
        .def_readonly("control_input", &SecondOrderModel::control_input)
        .def_readonly("disturbance_input", &SecondOrderModel::disturbance_input);

    py::class_<StateSpace>(m, "StateSpace")
        .def_readonly("A", &StateSpace::A)
        .def_readonly("B", &StateSpace::B)
        .def_readonly("F", &StateSpace::F);

    m.def("assemble", &assemble, py::arg("params"), py::arg("speed"), py::arg("config"));
    m.def("state_space", py::overload_cast<const SecondOrderModel&>(&state_space), py::arg("model"));
    m.def("reorder_matrix", &reorder_matrix);
    m.def("output_matrix", &output_matrix, py::arg("params"));
    m.def("output_matrix_full_state", &output_matrix_full_state, py::arg("params"));
    m.def("gain_matrix", [](const Eigen::VectorXd& gains) {
        validate_gains(gains);
        return gain_matrix(gains);
    }, py::arg("gains"));
    m.def("closed_loop", [](const StateSpace& ss, const BogieParameters& p, const Eigen::VectorXd& gains) {
        validate_gains(gains);
        return closed_loop(ss, p, gains);
    }, py::arg("state_space"), py::arg("params"), py::arg("gains"));
    m.def("closed_loop_reordered", [](const StateSpace& ss, const BogieParameters& p, const Eigen::VectorXd& gains) {
        validate_gains(gains);
        return closed_loop_reordered(ss, p, gains);
    }, py::arg("state_space"), py::arg("params"), py::arg("gains"));
}
