#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <complex>
#include <vector>

#include "bindings.hpp"
#include "bogie/batch.hpp"
#include "bogie/critical_speed.hpp"
#include "bogie/stability.hpp"

namespace py = pybind11;
using namespace bogie;

void bind_stability(py::module_& m) {
    m.attr("DEFAULT_NEUTRAL_TOLERANCE") = kDefaultNeutralTolerance;
    py::class_<Modes>(m, "Modes", "Eigenvalues [rad/s] and right eigenvectors (columns, unit 2-norm) of one case.")
        .def_readonly("values", &Modes::values)
        .def_readonly("vectors", &Modes::vectors);
    m.def("eigenvalues", &eigenvalues, py::arg("A"), py::call_guard<py::gil_scoped_release>());
    m.def("damping_ratio", &damping_ratio, py::arg("eigenvalue"));
    m.def("zeta_max", [](const Eigen::VectorXcd& values, double tol) { return zeta_max(values, tol); },
          py::arg("eigenvalues"), py::arg("neutral_tolerance") = kDefaultNeutralTolerance);

    m.def("zeta_max_batch",
          [](std::vector<BogieParameters> params, Eigen::VectorXd speeds, Eigen::MatrixXd gains,
             Configuration config, double tol, int threads) {
              const CaseBatch cases = make_batch(std::move(params), std::move(speeds), std::move(gains), config);
              py::gil_scoped_release release;
              return zeta_max_batch(cases, tol, threads);
          },
          py::arg("params"), py::arg("speeds"), py::arg("gains"), py::arg("config"),
          py::arg("neutral_tolerance") = kDefaultNeutralTolerance, py::arg("threads") = 0,
          "zeta_max of every case (params, speeds [m/s], gains (n, 4) or (0, 4)), broadcasting size-1 inputs.");

    m.def("eigenvalues_batch",
          [](std::vector<BogieParameters> params, Eigen::VectorXd speeds, Eigen::MatrixXd gains,
             Configuration config, int threads) {
              const CaseBatch cases = make_batch(std::move(params), std::move(speeds), std::move(gains), config);
              py::gil_scoped_release release;
              return eigenvalues_batch(cases, threads);
          },
          py::arg("params"), py::arg("speeds"), py::arg("gains"), py::arg("config"), py::arg("threads") = 0);

    m.def("modes_batch",
          [](std::vector<BogieParameters> params, Eigen::VectorXd speeds, Eigen::MatrixXd gains,
             Configuration config, int threads) {
              const CaseBatch cases = make_batch(std::move(params), std::move(speeds), std::move(gains), config);
              std::vector<Modes> result;
              {
                  py::gil_scoped_release release;
                  result = modes_batch(cases, threads);
              }
              const py::ssize_t n = static_cast<py::ssize_t>(result.size());
              const py::ssize_t s = 2 * dof_count(config);
              py::array_t<std::complex<double>> values({n, s});
              py::array_t<std::complex<double>> vectors({n, s, s});
              auto v = values.mutable_unchecked<2>();
              auto w = vectors.mutable_unchecked<3>();
              for (py::ssize_t i = 0; i < n; ++i)
                  for (py::ssize_t j = 0; j < s; ++j) {
                      v(i, j) = result[i].values(j);
                      for (py::ssize_t k = 0; k < s; ++k) w(i, k, j) = result[i].vectors(k, j);
                  }
              return py::make_tuple(values, vectors);
          },
          py::arg("params"), py::arg("speeds"), py::arg("gains"), py::arg("config"), py::arg("threads") = 0,
          "(eigenvalues (n, s), eigenvectors (n, s, s) with vectors[i][:, j] for eigenvalue j).");

    py::enum_<CriticalSpeedStatus>(m, "CriticalSpeedStatus")
        .value("found", CriticalSpeedStatus::found)
        .value("stable_throughout", CriticalSpeedStatus::stable_throughout)
        .value("unstable_at_lowest_speed", CriticalSpeedStatus::unstable_at_lowest_speed);
    py::class_<CriticalSpeedResult>(m, "CriticalSpeedResult")
        .def_readonly("status", &CriticalSpeedResult::status)
        .def_readonly("speed", &CriticalSpeedResult::speed)
        .def_readonly("lower_speed", &CriticalSpeedResult::lower_speed)
        .def_readonly("upper_speed", &CriticalSpeedResult::upper_speed)
        .def_readonly("evaluations", &CriticalSpeedResult::evaluations)
        .def_readonly("node_spread", &CriticalSpeedResult::node_spread);
    m.def("critical_speed",
          [](const BogieParameters& p, Eigen::MatrixXd gains, Configuration config, double lowest, double highest,
             int grid_points, double speed_tolerance, double tol, int threads) {
              if (gains.size() == 0) gains.resize(0, 4);
              py::gil_scoped_release release;
              return critical_speed(p, gains, config, lowest, highest, grid_points, speed_tolerance, tol, threads);
          },
          py::arg("params"), py::arg("gains"), py::arg("config"), py::arg("lowest"), py::arg("highest"),
          py::arg("grid_points"), py::arg("speed_tolerance"), py::arg("neutral_tolerance") = kDefaultNeutralTolerance,
          py::arg("threads") = 0);
}
