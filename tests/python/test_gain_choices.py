"""The gain choices (bogie.studies.gain_choices): each choice is what its definition says, the
symmetric designs are never better than the free ones, and bad input is refused."""

import numpy as np
import pytest

from bogie import PAPER_GAINS, BogieParameters
from bogie.cli import main
from bogie.linear.stability import zeta_max
from bogie.studies.gain_choices import CHOICES, GainChoices, GainChoicesSettings, gain_choices

FAULT = BogieParameters().with_yaw_damper_fault()
LINEAR_ONLY = GainChoicesSettings(oscillators=((5.0, 0.5), (9.0, 0.9)), nonlinear_hz=(), nonlinear_choices=())


@pytest.fixture(scope="module")
def choices(tmp_path_factory):
    return gain_choices(FAULT, LINEAR_ONLY, tmp_path_factory.mktemp("choices"))


def test_each_choice_is_what_it_says(choices):
    paper = choices.choice("5hz-0.5", "paper")
    assert paper.critical_delayed_kmh == pytest.approx(401.53, abs=0.01)  # as bogie critical-speed prints it
    assert paper.zeta_max == pytest.approx(-0.1577, abs=1e-4)  # section 4.1's pair on this bogie
    symmetric = choices.choice("9hz-0.9", "symmetric").gains
    assert symmetric[0] == symmetric[2] and symmetric[1] == symmetric[3]
    # The designs meet Eq. 13's zeta_set; the least-zeta ends are below it.
    for oscillator in ("5hz-0.5", "9hz-0.9"):
        assert choices.choice(oscillator, "least-effort").zeta_max <= -0.15 + 1e-6
        assert choices.choice(oscillator, "least-zeta").zeta_max < -0.15
    # The 9 Hz / 0.9 row of Fig. 9 e-f: only the symmetric least-zeta design destabilises the delayed loop.
    worst = {name: choices.choice("9hz-0.9", name).worst_low_speed_delayed for name in CHOICES}
    assert worst["symmetric-least-zeta"] > 0 and all(v < 0 for k, v in worst.items() if k != "symmetric-least-zeta")


def test_symmetric_designs_are_never_better_than_free_ones(choices):
    for oscillator in ("5hz-0.5", "9hz-0.9"):
        free, alike = choices.choice(oscillator, "least-effort"), choices.choice(oscillator, "symmetric")
        assert np.sum(np.square(alike.gains)) >= np.sum(np.square(free.gains)) * (1 - 1e-6)
        least, least_alike = choices.choice(oscillator, "least-zeta"), choices.choice(oscillator, "symmetric-least-zeta")
        assert least_alike.zeta_max >= least.zeta_max - 1e-9


def test_k1_has_no_influence_at_the_papers_condition(choices):
    without = zeta_max(FAULT, 350.0, (0.0, 40630.0, 0.0, 40630.0))
    assert choices.k1_influence == pytest.approx(zeta_max(FAULT, 350.0, PAPER_GAINS) - without, abs=1e-15)
    assert abs(choices.k1_influence) < 1e-5


def test_the_result_round_trips(choices, tmp_path):
    assert GainChoices.load(choices.save(tmp_path).parent) == choices


def test_bad_input_is_refused(tmp_path, capsys):
    with pytest.raises(ValueError, match="unknown gain choices"):
        gain_choices(FAULT, LINEAR_ONLY.replace(nonlinear_choices=("best",)), tmp_path)
    with pytest.raises(ValueError, match="delay_s"):
        gain_choices(FAULT, LINEAR_ONLY.replace(delay_s=0.0), tmp_path)
    with pytest.raises(ValueError, match="oscillator_frequency"):
        gain_choices(FAULT, LINEAR_ONLY.replace(oscillators=((-1.0, 0.5),)), tmp_path)
    with pytest.raises(SystemExit) as refused:
        main(["gain-choices", "--nonlinear-choices", "best", "--out", str(tmp_path)])
    assert refused.value.code == 2 and "invalid choice: 'best'" in capsys.readouterr().err


def test_the_command_offers_the_studys_choices():
    from bogie.cli.design import CHOICE_KEYS

    assert CHOICE_KEYS == CHOICES  # the parser names them without importing the study
