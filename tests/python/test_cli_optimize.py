import json

import numpy as np

from bogie.cli import main
from bogie.design.optimize import ParetoFront


def test_optimize_writes_fronts_selected_gains_and_figure(tmp_path, capsys):
    assert main(["optimize", "--population", "24", "--generations", "5", "--masses", "10", "850",
                 "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "Eq. 13 design" in out and "m_o = 850 kg" in out
    front = ParetoFront.load(tmp_path, "pareto_front_m850kg.json")
    assert front.settings["params"]["oscillator_mass"] == 850.0 and front.settings["params"]["yaw_damper_fault"]
    meta = json.loads((tmp_path / "pareto_front_m10kg.json").read_text())
    assert np.isfinite(meta["selected"]["zeta_max"])
    assert (tmp_path / "pareto_fronts.png").stat().st_size > 10_000
    assert not list(tmp_path.glob("checkpoint_*"))


def test_the_masses_fronts_run_in_parallel_as_each_alone_and_leave_nothing_to_resume(tmp_path, capsys):
    # Several masses: one process each on the sweep engine (one thread each). Each front must be the
    # one its mass gives alone (in this process, all cores). A finished run leaves no store or
    # checkpoint, so a rerun with other settings in the same folder runs afresh; equal masses are
    # refused in one line.
    common = ["optimize", "--population", "24", "--generations", "6"]
    both = tmp_path / "both"
    assert main(common + ["--masses", "10", "850", "--out", str(both)]) == 0
    for mass in (10, 850):
        assert main(common + ["--masses", str(mass), "--out", str(tmp_path / str(mass))]) == 0
        alone = np.load(tmp_path / str(mass) / f"pareto_front_m{mass}kg.npz")
        together = np.load(both / f"pareto_front_m{mass}kg.npz")
        assert all(np.array_equal(alone[k], together[k]) for k in alone.files)
    assert not list(both.glob("*store*")) and not list(both.glob("checkpoint_*"))
    assert main(["optimize", "--population", "24", "--generations", "3", "--masses", "10", "850", "--out", str(both)]) == 0
    assert ParetoFront.load(both, "pareto_front_m850kg.json").settings["generations"] == 3
    capsys.readouterr()
    assert main(common + ["--masses", "10", "10", "--out", str(tmp_path / "same")]) == 2
    assert "the masses must differ" in capsys.readouterr().err


def test_optimize_by_epsilon_writes_the_same_files_and_both_overlays(tmp_path, capsys):
    from bogie.studies.pareto_fronts import ParetoFronts

    assert main(["optimize", "--method", "epsilon", "--masses", "10", "--out", str(tmp_path / "e")]) == 0
    assert {p.name for p in (tmp_path / "e").iterdir()} == {"pareto_front_m10kg.npz", "pareto_front_m10kg.csv",
                                                          "pareto_front_m10kg.json", "pareto_fronts.png"}
    assert ParetoFront.load(tmp_path / "e", "pareto_front_m10kg.json").settings["method"] == "epsilon"
    args = ["optimize", "--method", "both", "--quick", "--population", "24", "--generations", "5", "--masses", "10",
            "--out", str(tmp_path / "b")]
    assert main(args) == 0
    assert "epsilon-constraint front" in capsys.readouterr().out
    both = ParetoFronts.load(tmp_path / "b")
    assert len(both.others) == 1 and both.others[0].settings["method"] == "epsilon"
    assert both.others[0].hypervolume() > both.fronts[0].hypervolume()  # 5 NSGA-II generations: far below


def test_design_map_quick_writes_figures_and_resumes(tmp_path, capsys):
    args = ["design-map", "--quick", "--masses", "10", "--out", str(tmp_path)]
    assert main(args) == 0
    data = json.loads((tmp_path / "fig2_design_map.json").read_text())
    assert np.array(data["zeta_max"]).shape == (1, 6, 6) and data["method"] == "gradient"  # the default
    assert (tmp_path / "fig4_mass_effect.png").stat().st_size > 10_000
    capsys.readouterr()
    stores = {p.name: p.read_text() for p in tmp_path.glob("*_store.jsonl")}
    assert len(stores) == 2
    assert main(args) == 0  # everything is in the stores: nothing is recomputed or appended
    assert {p.name: p.read_text() for p in tmp_path.glob("*_store.jsonl")} == stores
    assert json.loads((tmp_path / "fig2_design_map.json").read_text()) == data


def test_optimize_bad_settings_exit_cleanly(tmp_path, capsys):
    assert main(["optimize", "--bounds", "5", "-5", "--out", str(tmp_path)]) == 2
    assert "infeasible gain bounds" in capsys.readouterr().err
