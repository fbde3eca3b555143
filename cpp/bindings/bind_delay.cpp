#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <vector>

#include "bindings.hpp"
#include "bogie/batch.hpp"
#include "bogie/critical_speed.hpp"
#include "bogie/delay.hpp"
#include "bogie/stability.hpp"

namespace py = pybind11;
using namespace bogie;

namespace {
DelayOptions make_options(int nodes, double band, CtaForm form, double neutral_tolerance, int check_nodes = 0) {
    return DelayOptions{nodes, band, form, neutral_tolerance, check_nodes};
}
}  // namespace

void bind_delay(py::module_& m) {
    py::enum_<CtaForm>(m, "CtaForm", "How the CTA meshes the delay: the delayed signal only, or the whole state.")
        .value("reduced", CtaForm::reduced)
        .value("full", CtaForm::full);
    py::class_<DelayIndex>(m, "DelayIndex", "Band-limited stability index of the roots of a delay system.")
        .def_readonly("zeta_max", &DelayIndex::zeta_max)
        .def_readonly("spectral_abscissa", &DelayIndex::spectral_abscissa, "[1/s]")
        .def_readonly("roots_in_band", &DelayIndex::roots_in_band);

    m.attr("DEFAULT_NODES") = DelayOptions{}.nodes;
    m.attr("DEFAULT_BAND") = DelayOptions{}.band;
    m.attr("MIN_NODES") = kMinNodes;
    m.attr("MAX_NODES") = kMaxNodes;
    m.attr("MIN_RESOLVED_DELAY") = kMinResolvedDelay;
    m.def("chebyshev_differentiation", &chebyshev_differentiation, py::arg("N"));
    m.def("cta_full", &cta_full, py::arg("A0"), py::arg("A1"), py::arg("tau"), py::arg("N"));
    m.def("cta_reduced", &cta_reduced, py::arg("A0"), py::arg("Bd"), py::arg("Cd"), py::arg("tau"), py::arg("N"));
    m.def("band_limited_index",
          [](const Eigen::VectorXcd& values, double band, double tol) { return band_limited_index(values, band, tol); },
          py::arg("eigenvalues"), py::arg("band"), py::arg("neutral_tolerance") = kDefaultNeutralTolerance);
    m.def("delayed_index_batch",
          [](std::vector<BogieParameters> params, Eigen::VectorXd speeds, Eigen::MatrixXd gains, Eigen::VectorXd delays,
             int nodes, double band, CtaForm form, double tol, int threads, int check_nodes) {
              const CaseBatch cases = make_batch(std::move(params), std::move(speeds), std::move(gains), Configuration::with_oscillators);
              const DelayOptions options = make_options(nodes, band, form, tol, check_nodes);
              py::gil_scoped_release release;
              return delayed_index_batch(cases, delays, options, threads);
          },
          py::arg("params"), py::arg("speeds"), py::arg("gains"), py::arg("delays"), py::arg("nodes"), py::arg("band"),
          py::arg("form"), py::arg("neutral_tolerance") = kDefaultNeutralTolerance, py::arg("threads") = 0,
          py::arg("check_nodes") = 0,
          "Columns: zeta_max in the band, spectral abscissa in the band [1/s], roots in the band, and the index's "
          "spread against check_nodes nodes (NaN when check_nodes = 0).");
    m.def("delayed_modes_batch",
          [](std::vector<BogieParameters> params, Eigen::VectorXd speeds, Eigen::MatrixXd gains, Eigen::VectorXd delays,
             int nodes, double band, CtaForm form, int threads) {
              const CaseBatch cases = make_batch(std::move(params), std::move(speeds), std::move(gains), Configuration::with_oscillators);
              const DelayOptions options = make_options(nodes, band, form, kDefaultNeutralTolerance);
              py::gil_scoped_release release;
              return delayed_modes_batch(cases, delays, options, threads);
          },
          py::arg("params"), py::arg("speeds"), py::arg("gains"), py::arg("delays"), py::arg("nodes"), py::arg("band"),
          py::arg("form"), py::arg("threads") = 0,
          "Per case: the eigenvalues and the state part of the eigenvectors (columns).");
    m.def("critical_speed_delayed",
          [](const BogieParameters& p, Eigen::MatrixXd gains, double delay, int nodes, double band,
             CtaForm form, double lowest, double highest, int grid_points, double speed_tolerance,
             int threads, int check_nodes) {
              const DelayOptions options = make_options(nodes, band, form, kDefaultNeutralTolerance, check_nodes);
              py::gil_scoped_release release;
              return critical_speed_delayed(p, gains, delay, options, lowest, highest, grid_points, speed_tolerance,
                                            threads);
          },
          py::arg("params"), py::arg("gains"), py::arg("delay"), py::arg("nodes"), py::arg("band"), py::arg("form"),
          py::arg("lowest"), py::arg("highest"), py::arg("grid_points"), py::arg("speed_tolerance"),
          py::arg("threads") = 0, py::arg("check_nodes") = 0);
    m.def("delayed_system_matrix",
          [](std::vector<BogieParameters> params, Eigen::VectorXd speeds, Eigen::MatrixXd gains, Eigen::VectorXd delays,
             long long i, int nodes, double band, CtaForm form) {
              return delayed_system_matrix(make_batch(std::move(params), std::move(speeds), std::move(gains), Configuration::with_oscillators), delays, i,
                                           make_options(nodes, band, form, kDefaultNeutralTolerance));
          },
          py::arg("params"), py::arg("speeds"), py::arg("gains"), py::arg("delays"), py::arg("index"), py::arg("nodes"),
          py::arg("band"), py::arg("form"));
}
