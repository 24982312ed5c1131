"""The cycles the surface is built from: Scribble-guided, or global when there are (almost) no Scribbles."""
from __future__ import annotations

import numpy as np

from .face_cycles import FaceCycles
from .scribble_clusters import ScribbleClusters


def select_face_cycles(
    scribble_cycles: FaceCycles,
    global_cycles: FaceCycles,
    scribbles: ScribbleClusters,
    *,
    min_scribble_strokes: int = 3,
) -> FaceCycles:
    """Scribble-guided faces when the sketch has Scribble strokes, else the global search's.

    The paper: Scribbles are not required; without them the faces come from a search over
    the whole network. A sketch with fewer than ``min_scribble_strokes`` Scribble strokes is
    treated as one without: one or two strokes typed Scribble among all-curve strokes are
    more likely Shape strokes the classifier mistyped than the only faces the designer
    wants surfaced, and the Scribble-guided search would keep their face or none (the
    global search finds the faces they fill as well).

    Parameters
    ----------
    scribble_cycles : FaceCycles
        From :func:`~nodes.surface.discover_cycles.discover_cycles`.
    global_cycles : FaceCycles
        From :func:`~nodes.surface.discover_cycles_global.discover_cycles_global`.
    scribbles : ScribbleClusters
    min_scribble_strokes : int, default 3
        Fewest Scribble strokes for the Scribble-guided faces, >= 1 (1: any Scribble, the
        paper's reading). Our choice: all-curve sketches drawn by people (CASSIE's) get up to
        two strokes typed Scribble; the simulated MR.Sketch sketches have at least 8.

    Returns
    -------
    FaceCycles
        One of the two inputs, unchanged.

    Raises
    ------
    ValueError
        Inputs of the wrong methods, or *min_scribble_strokes* not an integer >= 1.
    """
    if scribble_cycles.method != "scribble" or global_cycles.method != "global":
        raise ValueError(f"expected Scribble-guided and global cycles, got methods {scribble_cycles.method!r} "
                         f"and {global_cycles.method!r}")
    if isinstance(min_scribble_strokes, bool) or not isinstance(min_scribble_strokes, (int, np.integer)) \
            or min_scribble_strokes < 1:
        raise ValueError(f"expected an integer min_scribble_strokes >= 1, got {min_scribble_strokes!r}")
    guided = scribbles.n_clusters > 0 and len(scribbles.stroke_id) >= min_scribble_strokes
    return scribble_cycles if guided else global_cycles
