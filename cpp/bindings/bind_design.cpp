#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <vector>

#include "bindings.hpp"
#include "bogie/gain_design.hpp"

namespace py = pybind11;
using namespace bogie;

namespace {

// The ends as arrays: gains (n, 4), zeta_max (n,), iterations (n,), evaluations (n,), converged (n,).
py::tuple as_arrays(const std::vector<GainSolution>& ends) {
    const py::ssize_t n = static_cast<py::ssize_t>(ends.size());
    py::array_t<double> gains({n, py::ssize_t{4}}), zeta(n);
    py::array_t<int> iterations(n), evaluations(n);
    py::array_t<bool> converged(n);
    auto g = gains.mutable_unchecked<2>();
    auto z = zeta.mutable_unchecked<1>();
    auto it = iterations.mutable_unchecked<1>();
    auto ev = evaluations.mutable_unchecked<1>();
    auto c = converged.mutable_unchecked<1>();
    for (py::ssize_t i = 0; i < n; ++i) {
        for (py::ssize_t j = 0; j < 4; ++j) g(i, j) = ends[i].gains(j);
        z(i) = ends[i].zeta_max;
        it(i) = ends[i].iterations;
        ev(i) = ends[i].evaluations;
        c(i) = ends[i].converged;
    }
    return py::make_tuple(gains, zeta, iterations, evaluations, converged);
}

constexpr const char* kReturns =
    " Returns (gains (n, 4), zeta_max (n,), SQP iterations (n,), mode-set evaluations (n,), converged (n,)), one "
    "end per start.";

}  // namespace

void bind_design(py::module_& m) {
    m.attr("FEASIBILITY") = kDesignFeasibility;
    m.attr("BACK_OFF_WINDOW") = kBackOffWindow;
    py::class_<GainCondition>(m, "GainCondition",
                              "One design condition: the bogie, speed [m/s], design delays [s] (empty: none), the "
                              "delayed roots' CTA (nodes, band [rad/s], form), the gain box, the modes per delay and "
                              "whether both actuators have the same gains (k1 = k3, k2 = k4).")
        .def(py::init([](const BogieParameters& params, double speed, std::vector<double> delays, int nodes,
                         double band, CtaForm form, double neutral_tolerance, Eigen::Vector4d low,
                         Eigen::Vector4d high, int modes, bool symmetric) {
                 GainCondition c{params, speed, std::move(delays), DelayOptions{nodes, band, form, neutral_tolerance, 0},
                                 low, high, modes, symmetric};
                 validate(c);
                 return c;
             }),
             py::arg("params"), py::arg("speed"), py::arg("delays"), py::arg("nodes"), py::arg("band"),
             py::arg("form"), py::arg("neutral_tolerance"), py::arg("low"), py::arg("high"), py::arg("modes"),
             py::arg("symmetric") = false)
        .def_property_readonly("guess_nodes", [](const GainCondition& c) { return guess_nodes(c); },
                               "Chebyshev nodes of the CTA that starts the exact delayed roots (and ranks screened "
                               "starts): ceil(longest delay * band) + 2, at least 8 (or the index's nodes, if "
                               "fewer), at most the index's nodes.");
    m.def("mode_set",
          [](const GainCondition& c, const Eigen::Vector4d& gains) {
              ModeSet set;
              {
                  py::gil_scoped_release release;
                  set = mode_set(c, gains);
              }
              return py::make_tuple(set.zeta, set.gradient);
          },
          py::arg("condition"), py::arg("gains"),
          "The condition's mode set at gains: (zeta (m,), d zeta / dk (m, 4)), every design delay's modes.");
    m.def("least_zeta_solutions",
          [](const GainCondition& c, const Eigen::MatrixXd& starts, int max_iterations, int threads) {
              std::vector<GainSolution> ends;
              {
                  py::gil_scoped_release release;
                  ends = least_zeta_solutions(c, starts, max_iterations, threads);
              }
              return as_arrays(ends);
          },
          py::arg("condition"), py::arg("starts"), py::arg("max_iterations"), py::arg("threads") = 0,
          (std::string("The least zeta_max from each start: min t s.t. zeta_i(k) <= t, by the SQP.") + kReturns).c_str());
    m.def("least_effort_solutions",
          [](const GainCondition& c, double zeta_set, const Eigen::MatrixXd& starts, int max_iterations, int threads) {
              std::vector<GainSolution> ends;
              {
                  py::gil_scoped_release release;
                  ends = least_effort_solutions(c, zeta_set, starts, max_iterations, threads);
              }
              return as_arrays(ends);
          },
          py::arg("condition"), py::arg("zeta_set"), py::arg("starts"), py::arg("max_iterations"),
          py::arg("threads") = 0,
          (std::string("Eq. 13 from each start: min sum k_j^2 s.t. zeta_i(k) <= zeta_set, by the SQP.") + kReturns)
              .c_str());
}
