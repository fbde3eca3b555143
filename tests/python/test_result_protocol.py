"""The result protocol (bogie._internal.result): save/load round trips with a schema version,
one figure from plot(ax=None) on given or new axes, a table and the figure in Jupyter."""

import dataclasses
import json

import matplotlib
import numpy as np
import pytest

from bogie import PAPER_GAINS, BogieParameters
from bogie.linear.control import Control
from bogie.studies.critical_speeds import CriticalSpeeds, CriticalSpeedSettings, critical_speeds
from bogie.studies.cta_accuracy import CtaAccuracySettings, cta_accuracy_study
from bogie.studies.linear_report import LinearReport, LinearReportSettings, linear_report
from bogie.studies.nonlinear_figures import TimeHistorySettings, fig10_time_histories
from bogie.studies.root_loci import RootLocusSettings, RootLocusStudy, root_loci
from bogie.studies.time_histories import TimeHistories

matplotlib.use("Agg")
FAULT = BogieParameters().with_yaw_damper_fault()


def _equal(a, b) -> bool:
    """Field by field, arrays by value (complex too), nested dataclasses by their fields."""
    if dataclasses.is_dataclass(a) and dataclasses.is_dataclass(b):
        return type(a) is type(b) and all(_equal(getattr(a, f.name), getattr(b, f.name))
                                          for f in dataclasses.fields(a) if f.compare)
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return np.shape(a) == np.shape(b) and np.allclose(np.asarray(a), np.asarray(b), rtol=0, atol=0)
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(_equal(x, y) for x, y in zip(a, b))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_equal(a[k], b[k]) for k in a)
    return a == b


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    folder = tmp_path_factory.mktemp("results")
    fifteen = Control.feedback(PAPER_GAINS, 0.015)
    made = {
        "critical": (critical_speeds(FAULT, CriticalSpeedSettings(control=fifteen, fault_only=True), folder / "a"),
                     CriticalSpeeds, folder / "a"),
        "report": (linear_report(BogieParameters(), LinearReportSettings(curve_speeds_kmh=(200.0, 400.0, 600.0)),
                                 folder / "b"), LinearReport, folder / "b"),
        "locus": (root_loci(FAULT, RootLocusSettings(speeds_kmh=(300.0, 400.0, 500.0), gains=PAPER_GAINS,
                                                     delay_s=0.015), folder / "c"), RootLocusStudy, folder / "c"),
        "accuracy": (cta_accuracy_study(FAULT, CtaAccuracySettings(), folder / "d"), None, folder / "d"),
        "histories": (fig10_time_histories(BogieParameters(), TimeHistorySettings(cases=("passive-fault",),
                                                                                  duration_s=1.0), folder / "e"),
                      TimeHistories, folder / "e"),
    }
    import bogie
    from bogie.delay import delay_system, delayed_eigenvalues, delayed_index, delayed_root_locus, refine_roots
    from bogie.design.optimize import optimize_gains
    from bogie.nonlinear import SimulationSettings, simulate
    from bogie.nonlinear.continuation import Cycle

    front = optimize_gains(FAULT, population=8, generations=2)
    cta_roots = delayed_eigenvalues(FAULT, 350.0, PAPER_GAINS, 0.015)
    # A cycle of a delayed case: complex multipliers and a history of forces, as continuation makes them.
    cycle = Cycle(400.0, 0.21, np.linspace(-1e-3, 1e-3, 16), 0.011, np.array([1.0 + 0j, 0.4 + 0.3j, 0.4 - 0.3j]),
                  2e-12, 4, True, np.arange(18.0).reshape(9, 2))

    low_level = {
        "modes": bogie.modal_analysis(FAULT, 350.0, PAPER_GAINS),
        "critical_speed": bogie.critical_speed(FAULT, PAPER_GAINS),
        "root_locus": bogie.root_locus(FAULT, (100.0, 300.0, 500.0), PAPER_GAINS, label="paper's gains"),
        "delayed_locus": delayed_root_locus(FAULT, (300.0, 400.0), PAPER_GAINS, 0.015, label="15 ms"),
        "delay_index": delayed_index(FAULT, np.array([300.0, 400.0]), PAPER_GAINS, 0.015),
        "front": front,
        "selected_design": front.select(),
        "refined_roots": refine_roots(*delay_system(FAULT, 350.0, PAPER_GAINS), 0.015,
                                      cta_roots[np.argsort(-cta_roots.real)][:4]),
        "cycle": cycle,
        "simulation": simulate(FAULT, 350.0, 0.003, PAPER_GAINS, 0.015, settings=SimulationSettings(duration_s=0.5)),
    }
    for name, result in low_level.items():
        result.save(folder / name)
        made[name] = (result, None, folder / name)
    return made


LOW_LEVEL = ["modes", "critical_speed", "root_locus", "delayed_locus", "delay_index", "front", "selected_design",
             "refined_roots", "cycle", "simulation"]


@pytest.mark.parametrize("name", ["critical", "report", "locus", "accuracy", "histories", *LOW_LEVEL])
def test_a_saved_result_loads_back_equal(results, name):
    result, cls, folder = results[name]
    loaded = (cls or type(result)).load(folder, result.file_name())
    assert _equal(loaded, result)
    data = json.loads((folder / result.file_name()).read_text(encoding="utf-8"))
    assert data["kind"] == type(result).__name__ and data["schema_version"] == type(result).SCHEMA_VERSION


def test_load_refuses_another_kind_and_another_version(results, tmp_path):
    result, _, folder = results["critical"]
    data = json.loads((folder / "result.json").read_text(encoding="utf-8"))
    (tmp_path / "result.json").write_text(json.dumps({**data, "schema_version": 99}), encoding="utf-8")
    with pytest.raises(ValueError, match="schema version 99"):
        CriticalSpeeds.load(tmp_path)
    with pytest.raises(ValueError, match="does not hold a LinearReport"):
        LinearReport.load(folder, "result.json")


@pytest.mark.parametrize("name", ["report", "locus", "accuracy", "histories", "root_locus", "delayed_locus", "front",
                                  "refined_roots", "cycle", "simulation"])
def test_plot_returns_one_figure_on_new_or_given_axes(results, name):
    import matplotlib.pyplot as plt

    result = results[name][0]
    made = result.plot()
    assert isinstance(made, matplotlib.figure.Figure)
    panels = len(made.axes)
    plt.close(made)
    figure, axes = plt.subplots(1, max(1, panels), squeeze=False)
    drawn = result.plot(axes[0] if panels > 1 else axes[0, 0])
    assert drawn is figure  # drawn on the axes given, not on new ones
    plt.close(figure)


def test_too_few_axes_are_refused(results):
    import matplotlib.pyplot as plt

    figure, ax = plt.subplots()
    with pytest.raises(ValueError, match="2 panels, got 1 axes"):
        results["locus"][0].plot(ax)  # the full view and the enlarged one
    plt.close(figure)


def test_jupyter_shows_a_table_and_the_figure(results):
    page = results["locus"][0]._repr_html_()
    assert page.startswith("<b>RootLocusStudy</b><table>") and "300.0 km/h" in page
    assert "<img src='data:image/png;base64," in page
    assert "<img" not in results["critical"][0]._repr_html_()  # no figure, no image
