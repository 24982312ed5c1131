"""Every geometric tolerance of the project, in one place (metres unless stated)."""
from __future__ import annotations

#: Relative distance under which a vertex counts as lying on its canvas (of the canvas size).
ON_CANVAS_REL = 1e-6
#: Length under which a vector is treated as zero when normalising.
ZERO_LENGTH = 1e-12
#: Allowed deviation of a unit vector's norm from 1.
UNIT_NORM = 1e-6
