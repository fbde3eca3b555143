#include <pybind11/stl.h>

#include <string>

#include "bindings.hpp"
#include "bogie/model.hpp"
#include "bogie/parameters.hpp"

namespace py = pybind11;
using bogie::BogieParameters;
using bogie::ParameterSpec;

void bind_parameters(py::module_& m) {
    py::class_<BogieParameters> cls(m, "BogieParameters", "Numeric bogie parameters (SI), validated in C++.");
    cls.def(py::init([](const py::kwargs& values) {
                BogieParameters p;
                for (const auto& [key, value] : values) {
                    const auto name = key.cast<std::string>();
                    if (name == "yaw_damper_fault") {
                        p.yaw_damper_fault = value.cast<bool>();
                        continue;
                    }
                    bool known = false;
                    for (const auto& spec : bogie::parameter_specs()) {
                        if (name == spec.name) {
                            p.*(spec.field) = value.cast<double>();
                            known = true;
                        }
                    }
                    if (!known) throw py::value_error("unknown parameter name '" + name + "'");
                }
                bogie::validate(p);
                return p;
            }),
            "Build from keyword values (unspecified ones take the defaults); raises ValueError.");
    for (const auto& spec : bogie::parameter_specs()) {
        auto field = spec.field;
        cls.def_property(
            spec.name, [field](const BogieParameters& p) { return p.*field; },
            [field](BogieParameters& p, double value) { p.*field = value; }, spec.meaning);
    }
    cls.def_readwrite("yaw_damper_fault", &BogieParameters::yaw_damper_fault);

    m.attr("MIN_SPEED_KMH") = bogie::kMinSpeedKmh;
    m.attr("MAX_SPEED_KMH") = bogie::kMaxSpeedKmh;
    m.attr("MAX_GAIN") = bogie::kMaxGain;
    m.def("validate", &bogie::validate, py::arg("params"), "Raise ValueError naming the first bad parameter.");
    m.def("oscillator_stiffness", &bogie::oscillator_stiffness, py::arg("params"), "k_o of Eq. 11 [N/m].");
    m.def("oscillator_damping", &bogie::oscillator_damping, py::arg("params"), "c_o of Eq. 11 [N s/m].");
    m.def("effective_yaw_damping", &bogie::effective_yaw_damping, py::arg("params"),
          "c_sx in use, with the fault factor applied when faulty [N s/m].");
    py::class_<ParameterSpec>(m, "ParameterSpec", "Name, unit, meaning, default and allowed range of one numeric parameter.")
        .def_property_readonly("name", [](const ParameterSpec& s) { return s.name; })
        .def_property_readonly("symbol", [](const ParameterSpec& s) { return s.symbol; })
        .def_property_readonly("unit", [](const ParameterSpec& s) { return s.unit; })
        .def_property_readonly("meaning", [](const ParameterSpec& s) { return s.meaning; })
        .def_property_readonly("default", [](const ParameterSpec& s) { return BogieParameters{}.*(s.field); },
                               "The value of a default BogieParameters (SI).")
        .def_readonly("lower", &ParameterSpec::lower)
        .def_readonly("upper", &ParameterSpec::upper)
        .def_readonly("lower_inclusive", &ParameterSpec::lower_inclusive)
        .def_readonly("upper_inclusive", &ParameterSpec::upper_inclusive)
        .def_property_readonly("range", [](const ParameterSpec& s) { return bogie::describe_range(s); },
                               "The allowed range as the messages print it, \"(0, inf)\".");
    m.def("parameter_specs", &bogie::parameter_specs,
          "Name, symbol, unit, meaning, default and allowed range of every numeric parameter.");
}
