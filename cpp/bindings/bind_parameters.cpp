#include <pybind11/stl.h>

#include <string>

#include "bindings.hpp"
#include "bogie/model.hpp"
#include "bogie/parameters.hpp"

namespace py = pybind11;
using bogie::BogieParameters;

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
    m.def("parameter_specs", [] {
        const BogieParameters defaults;
        py::list specs;
        for (const auto& s : bogie::parameter_specs()) {
            py::dict d;
            d["name"] = s.name;
            d["symbol"] = s.symbol;
            d["unit"] = s.unit;
            d["meaning"] = s.meaning;
            d["default"] = defaults.*(s.field);
            d["lower"] = s.lower;
            d["upper"] = s.upper;
            d["lower_inclusive"] = s.lower_inclusive;
            d["upper_inclusive"] = s.upper_inclusive;
            d["range"] = bogie::describe_range(s);
            specs.append(d);
        }
        return specs;
    }, "Name, symbol, unit, meaning, default and allowed range of every numeric parameter.");
}
