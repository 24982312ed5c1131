"""The per-stroke feature table of one sketch (input of the stroke type classifier)."""
from __future__ import annotations

import hashlib
from dataclasses import dataclass

import numpy as np

#: The paper's 11 features, spelled and ordered as in its Table "Extracted features".
FEATURES: tuple[str, ...] = (
    "AvgPressure",
    "AvgSpeed",
    "AvgTilt",
    "ColorShift",
    "Density",
    "Dist",
    "Duration",
    "Length",
    "Order",
    "PrimSegCount",
    "Straightness",
)
#: Column GEO of the paper's relevance table: the feature involves geometry-related properties.
GEO: tuple[bool, ...] = (False, False, False, False, True, True, False, True, False, True, True)
#: Column STY of the paper's relevance table: the feature involves stylus-related properties.
STY: tuple[bool, ...] = (True, True, True, True, True, False, True, False, True, True, False)


@dataclass(frozen=True, eq=False)
class FeatureTable:
    """The 11 features of every stroke of one sketch.

    Rows follow the sketch's stroke order (the order of its ``offsets``), not drawing order.

    Attributes
    ----------
    names : tuple of str, length 11
        Feature names (:data:`FEATURES`).
    values : (n, 11) float64
        One row per stroke; NaN where the source lacks a feature's inputs (see
        :attr:`missing`). Units: AvgPressure in [0, 1]; AvgSpeed m/s; AvgTilt rad;
        ColorShift in RGB units (colours in [0, 1]); Density, Order and Straightness
        dimensionless; Dist and Length metres; Duration seconds; PrimSegCount a count.
    stroke_id : (n,) int64
        Stroke ids of the sketch.
    label : (n,) int8 or None
        1 Shape, 0 Scribble, −1 Noise, when the sketch is labelled.
    geo, sty : tuple of bool, length 11
        The paper's GEO / STY columns per feature (:data:`GEO`, :data:`STY`).
    missing : tuple of str
        One ``"Name: reason"`` line per feature whose column is entirely NaN.
    """

    names: tuple[str, ...]
    values: np.ndarray
    stroke_id: np.ndarray
    label: np.ndarray | None
    geo: tuple[bool, ...]
    sty: tuple[bool, ...]
    missing: tuple[str, ...]

    def __post_init__(self) -> None:
        k = len(self.names)
        if len(self.geo) != k or len(self.sty) != k:
            raise ValueError(f"expected {k} geo and sty flags, got {len(self.geo)} and {len(self.sty)}")
        values = np.asarray(self.values)
        if values.ndim != 2 or values.shape[1] != k:
            raise ValueError(f"expected values of shape (n, {k}), got {values.shape}")
        n = values.shape[0]
        if np.shape(self.stroke_id) != (n,):
            raise ValueError(f"expected stroke_id of shape ({n},), got {np.shape(self.stroke_id)}")
        if self.label is not None and np.shape(self.label) != (n,):
            raise ValueError(f"expected label of shape ({n},) or None, got {np.shape(self.label)}")

    @property
    def n_strokes(self) -> int:
        return int(self.values.shape[0])

    def column(self, name: str) -> np.ndarray:
        """(n,) float64 copy of the values of feature *name* (paper spelling)."""
        if name not in self.names:
            raise ValueError(f"expected a feature name in {self.names}, got {name!r}")
        return self.values[:, self.names.index(name)].copy()

    def digest(self) -> str:
        """BLAKE2b-128 hex digest of the feature values and stroke ids (identifies a sketch's table).

        The classifier uses it to recognise a training sketch (and hold it out) by content,
        whatever the sketch is called.
        """
        h = hashlib.blake2b(digest_size=16)
        h.update(",".join(self.names).encode())
        h.update(np.ascontiguousarray(self.values, dtype="<f8").tobytes())
        h.update(np.ascontiguousarray(self.stroke_id, dtype="<i8").tobytes())
        return h.hexdigest()
