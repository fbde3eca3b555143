#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <complex>
#include <limits>
#include <vector>

#include "bindings.hpp"
#include "bogie/sensitivity.hpp"

namespace py = pybind11;
using namespace bogie;

namespace {

// The cases' modes as arrays (cases, modes[, variables]); a case with fewer modes than asked has
// NaN in the rest.
py::tuple as_arrays(const std::vector<CaseSensitivity>& result, int modes, py::ssize_t variables) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const py::ssize_t n = static_cast<py::ssize_t>(result.size()), m = modes;
    py::array_t<std::complex<double>> values({n, m}), d_values({n, m, variables});
    py::array_t<double> zeta({n, m}), d_zeta({n, m, variables}), residual({n, m});
    auto v = values.mutable_unchecked<2>();
    auto dv = d_values.mutable_unchecked<3>();
    auto z = zeta.mutable_unchecked<2>();
    auto dz = d_zeta.mutable_unchecked<3>();
    auto r = residual.mutable_unchecked<2>();
    for (py::ssize_t i = 0; i < n; ++i)
        for (py::ssize_t j = 0; j < m; ++j) {
            const bool present = j < static_cast<py::ssize_t>(result[i].size());
            const ModeSensitivity* mode = present ? &result[i][j] : nullptr;
            v(i, j) = present ? mode->eigenvalue : std::complex<double>(nan, nan);
            z(i, j) = present ? mode->zeta : nan;
            r(i, j) = present ? mode->residual : nan;
            for (py::ssize_t k = 0; k < variables; ++k) {
                dv(i, j, k) = present ? mode->d_eigenvalue(k) : std::complex<double>(nan, nan);
                dz(i, j, k) = present ? mode->d_zeta(k) : nan;
            }
        }
    return py::make_tuple(values, zeta, d_values, d_zeta, residual);
}

SensitivityOptions make_options(int modes, std::vector<int> parameters, double neutral_tolerance, double band) {
    return SensitivityOptions{modes, std::move(parameters), neutral_tolerance, band};
}

constexpr const char* kReturns =
    "(eigenvalues (n, modes) [rad/s], zeta (n, modes), d_eigenvalues (n, modes, variables), d_zeta (n, modes, "
    "variables), residuals (n, modes)); modes by zeta, decreasing, NaN where a case has fewer; variables: k1..k4, "
    "then the parameters by index";

}  // namespace

void bind_sensitivity(py::module_& m) {
    m.def("mode_sensitivities_batch",
          [](std::vector<BogieParameters> params, Eigen::VectorXd speeds, Eigen::MatrixXd gains, Configuration config,
             int modes, std::vector<int> parameters, double tol, double band, int threads) {
              const CaseBatch cases = make_batch(std::move(params), std::move(speeds), std::move(gains), config);
              const SensitivityOptions options = make_options(modes, std::move(parameters), tol, band);
              std::vector<CaseSensitivity> result;
              {
                  py::gil_scoped_release release;
                  result = mode_sensitivities_batch(cases, options, threads);
              }
              return as_arrays(result, modes, 4 + static_cast<py::ssize_t>(options.parameters.size()));
          },
          py::arg("params"), py::arg("speeds"), py::arg("gains"), py::arg("config"), py::arg("modes"),
          py::arg("parameters"), py::arg("neutral_tolerance") = kDefaultNeutralTolerance,
          py::arg("band") = kInf, py::arg("threads") = 0, (std::string("Undelayed closed loop: ") + kReturns).c_str());
}

void bind_delayed_sensitivity(py::module_& m) {
    m.def("delayed_mode_sensitivities_batch",
          [](std::vector<BogieParameters> params, Eigen::VectorXd speeds, Eigen::MatrixXd gains, Eigen::VectorXd delays,
             int nodes, double band, CtaForm form, int modes, std::vector<int> parameters, double tol, int threads) {
              const CaseBatch cases = make_batch(std::move(params), std::move(speeds), std::move(gains),
                                                 Configuration::with_oscillators);
              const DelayOptions delay{nodes, band, form, tol, 0};
              const SensitivityOptions options = make_options(modes, std::move(parameters), tol, kInf);
              std::vector<CaseSensitivity> result;
              {
                  py::gil_scoped_release release;
                  result = delayed_mode_sensitivities_batch(cases, delays, delay, options, threads);
              }
              return as_arrays(result, modes, 5 + static_cast<py::ssize_t>(options.parameters.size()));
          },
          py::arg("params"), py::arg("speeds"), py::arg("gains"), py::arg("delays"), py::arg("nodes"),
          py::arg("band"), py::arg("form"), py::arg("modes"), py::arg("parameters"),
          py::arg("neutral_tolerance") = kDefaultNeutralTolerance, py::arg("threads") = 0,
          (std::string("Exact roots of the delayed loop (CTA roots refined by Newton): ") + kReturns +
           ", then the delay [s]").c_str());
    py::class_<RefinedRoot>(m, "RefinedRoot", "A root of det(lambda I - A0 - A1 exp(-lambda tau)) = 0 by Newton.")
        .def_readonly("value", &RefinedRoot::value, "[rad/s]")
        .def_readonly("right", &RefinedRoot::right)
        .def_readonly("left", &RefinedRoot::left)
        .def_readonly("residual", &RefinedRoot::residual, "|M v| / |M|_F")
        .def_readonly("iterations", &RefinedRoot::iterations)
        .def_readonly("converged", &RefinedRoot::converged);
    m.def("refine_delayed_root", &refine_delayed_root, py::arg("A0"), py::arg("A1"), py::arg("tau"), py::arg("guess"),
          py::arg("tolerance") = 1e-13, py::arg("max_iterations") = 30, py::call_guard<py::gil_scoped_release>());
}
