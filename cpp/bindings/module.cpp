#include "bindings.hpp"

PYBIND11_MODULE(_core, m) {
    m.doc() = "Compiled core of bogie: model assembly and batch eigen-analysis (SI units).";
    bind_parameters(m);
    bind_model(m);
    bind_stability(m);
    bind_delay(m);
    bind_nonlinear(m);
}
