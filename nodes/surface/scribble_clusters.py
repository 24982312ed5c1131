"""Groups of Scribble strokes filling the same face (output of Scribble stroke clustering)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class ScribbleClusters:
    """The cluster of every stroke classified Scribble, with the pairwise scores used.

    Attributes
    ----------
    stroke_id : (m,) int64
        Ids of the Scribble strokes, in the sketch's stroke order.
    stroke_index : (m,) int64
        Row of each in the sketch (``sketch.offsets`` index).
    cluster : (m,) int64
        Cluster of each stroke, 0..K−1 numbered by first stroke; DBSCAN noise strokes are
        singleton clusters.
    n_clusters : int
        K.
    eps : float
        DBSCAN ε used on the distances 1 − clip(score, 0, 1).
    eps_source : str
        ``"knee"``, ``"fallback"`` or ``"given"``.
    pairs : (p, 2) int64
        Rows (i < j, indices into ``stroke_id``) of the pairs with a score other than 0.
    scores : (p,) float64
        Score_Scribble of those pairs (may be negative through the Shape-stroke penalty).
    n_candidates : int
        Pairs examined (bounding boxes within the matching radius).
    """

    stroke_id: np.ndarray
    stroke_index: np.ndarray
    cluster: np.ndarray
    n_clusters: int
    eps: float
    eps_source: str
    pairs: np.ndarray
    scores: np.ndarray
    n_candidates: int

    def __post_init__(self) -> None:
        m = len(self.stroke_id)
        for name in ("stroke_index", "cluster"):
            if np.shape(getattr(self, name)) != (m,):
                raise ValueError(f"expected {name} of shape ({m},), got {np.shape(getattr(self, name))}")
        p = len(self.pairs)
        if np.shape(self.pairs) != (p, 2) or np.shape(self.scores) != (p,):
            raise ValueError(f"expected pairs (p, 2) and scores (p,), got {np.shape(self.pairs)} and "
                             f"{np.shape(self.scores)}")

    def members(self, k: int) -> np.ndarray:
        """Rows (indices into ``stroke_id``) of cluster *k*."""
        return np.flatnonzero(self.cluster == k)
