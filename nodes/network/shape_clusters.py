"""Groups of Shape strokes depicting the same edge (output of Shape stroke clustering)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

EPS_SOURCES = ("knee", "fallback", "given")


@dataclass(frozen=True, eq=False)
class ShapeClusters:
    """The cluster of every Shape stroke, with the pairwise scores the clustering used.

    Attributes
    ----------
    stroke_id : (m,) int64
        Stroke ids, in the order of :class:`~nodes.network.preprocessed_strokes.PreprocessedStrokes`.
    cluster : (m,) int64
        Cluster of each stroke, 0..n_clusters − 1, numbered in the order of each cluster's
        first stroke (DBSCAN noise strokes are singleton clusters).
    n_clusters : int
        Number of clusters K.
    eps : float
        The DBSCAN ε used, in distance units (distance = 1 − Score_Shape, in [0, 1]).
    eps_source : str
        ``"knee"`` (Kneedle on the sorted 1-NN distances), ``"fallback"`` (no usable knee)
        or ``"given"`` (passed in by the caller).
    pairs : (p, 2) int64
        Stroke pairs ``(i, j)``, ``i < j``, indices into the strokes (not ids), that were
        examined and scored above 0; sorted lexicographically.
    scores : (p,) float64
        Symmetric Score_Shape of each pair, in (0, 1].
    n_candidates : int
        Number of stroke pairs examined (bounding boxes within the matching radius, plus
        the end-to-end pairs the continuation score examined); every other pair scored 0
        without being examined.
    """

    stroke_id: np.ndarray
    cluster: np.ndarray
    n_clusters: int
    eps: float
    eps_source: str
    pairs: np.ndarray
    scores: np.ndarray
    n_candidates: int

    def __post_init__(self) -> None:
        m = len(self.stroke_id)
        if np.shape(self.stroke_id) != (m,):
            raise ValueError(f"expected stroke_id of shape (m,), got {np.shape(self.stroke_id)}")
        if np.shape(self.cluster) != (m,):
            raise ValueError(f"expected cluster of shape ({m},), got {np.shape(self.cluster)}")
        if m and (self.cluster.min() < 0 or self.cluster.max() != self.n_clusters - 1):
            raise ValueError(
                f"expected cluster labels 0..{self.n_clusters - 1}, "
                f"got {int(self.cluster.min())}..{int(self.cluster.max())}"
            )
        if not m and self.n_clusters != 0:
            raise ValueError(f"expected n_clusters 0 without strokes, got {self.n_clusters}")
        p = len(self.scores)
        if np.shape(self.pairs) != (p, 2):
            raise ValueError(f"expected pairs of shape ({p}, 2), got {np.shape(self.pairs)}")
        if np.shape(self.scores) != (p,):
            raise ValueError(f"expected scores of shape (p,), got {np.shape(self.scores)}")
        if self.eps_source not in EPS_SOURCES:
            raise ValueError(f"expected eps_source in {EPS_SOURCES}, got {self.eps_source!r}")
        if not (np.isfinite(self.eps) and self.eps > 0):
            raise ValueError(f"expected eps > 0, got {self.eps}")
        if self.n_candidates < p:
            raise ValueError(f"expected n_candidates >= {p} scored pairs, got {self.n_candidates}")

    @property
    def n_strokes(self) -> int:
        return len(self.stroke_id)

    def members(self, k: int) -> np.ndarray:
        """(n_k,) int64 indices (into the strokes) of cluster ``k``, ascending."""
        return np.flatnonzero(self.cluster == k)
