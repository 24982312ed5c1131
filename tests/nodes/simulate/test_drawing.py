from __future__ import annotations

import numpy as np
import pytest

from nodes.canvas.canvas_transform import canvas_transform
from nodes.simulate._drawing import draw_on_canvas
from nodes.simulate.blueprint import Canvas

CUBE = Canvas("cube", canvas_transform(np.array([0.0, 0.0, 1.0]), [1, 0, 0], [0, 1, 0], size=(2.0, 2.0, 2.0)))


def _length(p: np.ndarray) -> float:
    return float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum())


@pytest.mark.parametrize("seed", range(12))
def test_a_stroke_along_a_cube_edge_does_not_skid_over_the_next_side(seed):
    # the top edge of the +y side, drawn with a 1 cm wander and 2 mm tremor across the edge: seen
    # edge-on, the top side turns each sample's tremor into a jump of up to metres along it
    rng = np.random.default_rng(seed)
    u = np.linspace(-0.9, 0.9, 200)
    uv = np.column_stack([u, 1.0 + 0.01 * np.sin(3 * u + seed) + rng.normal(0, 0.002, len(u))])
    drawn = draw_on_canvas(uv, np.linspace(0, 1, len(u)), CUBE, CUBE, 0, rng, 2.0, (1, 1.0))
    assert drawn is not None
    assert _length(drawn.positions) < 1.5 * _length(uv)
    assert np.abs(drawn.positions[:, 1]).max() <= 1.0 + 1e-9  # on the cube
    assert (drawn.positions[:, 1] > 0.5).all()  # near the drawn side, not far back on the top


def test_the_viewpoint_is_chosen_so_that_a_stroke_along_a_cube_edge_stays_on_the_canvas():
    # over seeds, the stroke along the edge keeps most of its samples: among the viewpoints
    # tried, one from which rays passing just outside the side still hit the cube is chosen
    kept = []
    for seed in range(12):
        rng = np.random.default_rng(seed)
        u = np.linspace(-0.9, 0.9, 200)
        uv = np.column_stack([u, 1.0 + 0.01 * np.sin(3 * u + seed) + rng.normal(0, 0.002, len(u))])
        drawn = draw_on_canvas(uv, np.linspace(0, 1, len(u)), CUBE, CUBE, 0, rng, 2.0, (1, 1.0))
        kept.append(len(drawn.positions) / len(uv))
    assert np.median(kept) == 1.0 and np.mean(kept) > 0.85  # (before: about half lost, median 0.55)
