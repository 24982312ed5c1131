from __future__ import annotations

from dataclasses import asdict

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
