from __future__ import annotations

from dataclasses import asdict

import pytest

from nodes.simulate.style import participant_style


def test_deterministic_per_participant_and_seed():
    assert participant_style("P01", seed=0) == participant_style("P01", seed=0)
    assert participant_style("P01", seed=0) != participant_style("P02", seed=0)
    assert participant_style("P01", seed=0) != participant_style("P01", seed=1)


def test_ranges_of_the_behaviour_model():
    for p in [f"P{i:02d}" for i in range(1, 11)] + ["E01", "E02"]:
        s = participant_style(p)
        assert 0.2 <= s.lateral_dev <= 0.6 and 0.05 <= s.jitter <= 0.1 and s.end_error <= 1.5
        assert 0.7 <= s.scribble_share <= 1.0 and 0.4 <= s.scribble_fill[0] <= s.scribble_fill[1] <= 0.9
        assert s.sample_hz in (60.0, 120.0, 240.0)
        assert 0 <= s.pressure_mean <= 1
        assert all(0 <= c <= 1 for c in (*s.colour_shape, *s.colour_scribble))


def test_some_participants_use_one_colour_and_some_two():
    same = [participant_style(f"P{i:02d}").colour_shape == participant_style(f"P{i:02d}").colour_scribble
            for i in range(1, 11)]
    assert any(same) and not all(same)
    assert len({tuple(asdict(participant_style(f"P{i:02d}")).values()) for i in range(1, 11)}) == 10


def test_the_real_model_keeps_every_other_habit_and_draws_its_own_in_range():
    from nodes.simulate.style import REAL_HOOK_ANGLE, REAL_RANGES, REAL_SAMPLE_HZ

    own = {"wobble", "wobble_spread", "end_error_length", "hook_prob", "hook_length", "hook_angle", "split_prob",
           "sample_spread", "sample_hz"}
    for p in [f"P{i:02d}" for i in range(1, 11)] + ["E01", "E02"]:
        paper, real = asdict(participant_style(p)), asdict(participant_style(p, noise_model="real"))
        assert {k: v for k, v in paper.items() if k not in own} == {k: v for k, v in real.items() if k not in own}
        assert paper["wobble"] == paper["end_error_length"] == paper["sample_spread"] == 0.0
        for name, (lo, hi) in REAL_RANGES.items():
            value = real["hook_length"][1] if name == "hook_length_max" else real[name]
            assert lo <= value <= hi
        assert real["sample_hz"] in REAL_SAMPLE_HZ and tuple(real["hook_angle"]) == REAL_HOOK_ANGLE


def test_the_paper_model_is_the_default():
    assert participant_style("P04", seed=3, noise_model="paper") == participant_style("P04", seed=3)


@pytest.mark.parametrize("model", ["", "Paper", "REAL", "noisy", None, 1])
def test_unknown_noise_models_are_rejected(model):
    with pytest.raises(ValueError, match="expected a noise model in"):
        participant_style("P01", noise_model=model)
