#include "bindings.hpp"

// bogie._core has one submodule per layer of the Python package that uses it:
//   linear     the parameters (BogieParameters, ParameterSpec, validate), the model (Configuration,
//              assembly, state space), eigen-solves, zeta_max and the critical speed;
//   delay      the CTA (CtaForm), the band-limited index, delayed modes, the delayed critical speed;
//   nonlinear  contact geometry, disturbance, integration options, simulate_batch and its result;
//   design     the gain designs of one condition by the SQP on exact sensitivities.
// What several submodules share lives in the lowest one, as in the Python layers: delay and
// nonlinear build on the linear model, so BogieParameters, Configuration, Modes and
// CriticalSpeedResult are registered (first) in linear and the others take and return them.
// validate is an overload set per submodule: linear.validate(params),
// nonlinear.validate(options | disturbance).
PYBIND11_MODULE(_core, m) {
    m.doc() = "Compiled core of bogie (SI units): the linear model, the delayed control's CTA, the nonlinear RK4.";
    auto linear = m.def_submodule("linear", "Parameters, model assembly, batch eigen-analysis, the critical speed.");
    bind_parameters(linear);
    bind_model(linear);
    bind_stability(linear);
    bind_sensitivity(linear);
    auto delay = m.def_submodule("delay", "The delayed control: the CTA, its band-limited index and critical speed.");
    bind_delay(delay);
    bind_delayed_sensitivity(delay);
    auto nonlinear = m.def_submodule("nonlinear", "The nonlinear bogie: contact, disturbance, RK4 runs in batches.");
    bind_nonlinear(nonlinear);
    auto design = m.def_submodule("design", "Gain designs (least zeta_max, Eq. 13) by the SQP on the modes' sensitivities.");
    bind_design(design);
}
