"""Tests of the choice between Scribble-guided and global cycles."""
from __future__ import annotations

import pytest

from nodes.surface.discover_cycles_global import discover_cycles_global
from nodes.surface.select_face_cycles import select_face_cycles

from .helpers import cube, scribble_clusters


def test_global_cycles_only_without_scribbles():
    glob = discover_cycles_global(cube())
    guided = _guided(glob)
    assert select_face_cycles(guided, glob, scribble_clusters([0, 0, 1])) is guided
    assert select_face_cycles(guided, glob, scribble_clusters([])) is glob


def test_one_or_two_scribble_strokes_count_as_none():
    glob = discover_cycles_global(cube())
    guided = _guided(glob)
    assert select_face_cycles(guided, glob, scribble_clusters([0, 1])) is glob
    assert select_face_cycles(guided, glob, scribble_clusters([0])) is glob
    # The paper's reading: any Scribble stroke selects the Scribble-guided faces.
    assert select_face_cycles(guided, glob, scribble_clusters([0]), min_scribble_strokes=1) is guided


@pytest.mark.parametrize("value", [0, -1, 2.5, True, "3"])
def test_invalid_min_scribble_strokes(value):
    glob = discover_cycles_global(cube())
    with pytest.raises(ValueError, match="expected an integer min_scribble_strokes >= 1, got"):
        select_face_cycles(_guided(glob), glob, scribble_clusters([0, 0, 0]), min_scribble_strokes=value)


def _guided(glob):
    from nodes.surface.face_cycles import FaceCycles

    return FaceCycles(cycle_curves=glob.cycle_curves, cycle_reversed=glob.cycle_reversed, face_cycle=glob.face_cycle,
                      face_holes=glob.face_holes, face_cluster=glob.face_cluster * 0, face_cost=glob.face_cost,
                      method="scribble")


def test_swapped_inputs_are_rejected():
    glob = discover_cycles_global(cube())
    with pytest.raises(ValueError, match="expected Scribble-guided and global cycles"):
        select_face_cycles(glob, glob, scribble_clusters([0]))
