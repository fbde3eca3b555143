"""Each step of ``bogie reproduce`` runs the study its report names: the step's equivalent
``bogie`` command, parsed by the command line, gives the same settings and parameters."""

import json
from pathlib import Path

import pytest

from bogie import BogieParameters
from bogie.cli import build_parser
from bogie.cli import options as shared
from bogie.reproduce import LEVELS, steps

REFERENCE = json.loads((Path(__file__).parent / "data" / "smoke_reference.json").read_text(encoding="utf-8"))


def _parsed(step, parameters: Path):
    where = [step.output, "result.json"] if step.output == "--json" else ["--out", "out"]
    return build_parser().parse_args([*step.command, "--params", str(parameters), *where])


@pytest.mark.parametrize("level", LEVELS)
def test_the_command_of_every_step_gives_its_settings_and_parameters(level, tmp_path):
    params = BogieParameters().replace(equivalent_conicity=0.18)  # not the default: the file is read
    toml = tmp_path / "parameters.toml"
    params.to_toml(toml)
    for step in steps(level):
        args = _parsed(step, toml)
        assert args.settings(args) == step.settings, step.name
        assert shared.params(args) == step.parameters(params), step.name


def test_the_steps_record_the_commands_of_before_the_redesign():
    # The smoke reproduction of before (tests/python/data/smoke_reference.json): same commands.
    assert {s.name: s.shown() for s in steps("smoke")} == REFERENCE["commands"]


def test_a_wrong_setting_is_seen(tmp_path):
    # The check above compares settings objects: a step that ran other settings would fail it.
    step = steps("smoke")[3]  # Fig. 5
    toml = tmp_path / "parameters.toml"
    BogieParameters().to_toml(toml)
    args = _parsed(step, toml)
    assert args.settings(args) != step.settings.replace(delays_s=(0.0, 0.015))
