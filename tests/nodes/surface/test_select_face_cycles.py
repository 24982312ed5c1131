"""Tests of the choice between Scribble-guided and global cycles."""
from __future__ import annotations

import pytest

from nodes.surface.discover_cycles_global import discover_cycles_global
from nodes.surface.select_face_cycles import select_face_cycles

from .helpers import cube, scribble_clusters


def test_global_cycles_only_without_scribbles():
    glob = discover_cycles_global(cube())
    guided = _guided(glob)
    assert select_face_cycles(guided, glob, scribble_clusters([0, 1])) is guided
    assert select_face_cycles(guided, glob, scribble_clusters([])) is glob


def _guided(glob):
    from nodes.surface.face_cycles import FaceCycles

    return FaceCycles(cycle_curves=glob.cycle_curves, cycle_reversed=glob.cycle_reversed, face_cycle=glob.face_cycle,
                      face_holes=glob.face_holes, face_cluster=glob.face_cluster * 0, face_cost=glob.face_cost,
                      method="scribble")


def test_swapped_inputs_are_rejected():
    glob = discover_cycles_global(cube())
    with pytest.raises(ValueError, match="expected Scribble-guided and global cycles"):
        select_face_cycles(glob, glob, scribble_clusters([0]))
