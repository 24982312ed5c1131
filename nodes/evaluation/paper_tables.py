"""Figures printed in the paper, to set ours beside (typed from its runtime table, Table "RUNTIMES")."""
from __future__ import annotations

#: Sketch id -> scale (diameter of the axis-aligned bounding box, metres), strokes, and the
#: seconds of stages (i) stroke type prediction, (ii) clustering Shape strokes, (iii) topology
#: recovery, (iv) clustering Scribble strokes, on an Apple M1 (8-core CPU, 16 GB).
PAPER_RUNTIMES: dict[str, dict[str, float]] = {
    "P01_03": {"scale": 7.2, "strokes": 198, "i": 25.1, "ii": 4.7, "iii": 108.8, "iv": 5.6},
    "P02_03": {"scale": 3.2, "strokes": 28, "i": 4.4, "ii": 1.5, "iii": 1.5, "iv": 1.4},
    "P04_02": {"scale": 12.1, "strokes": 54, "i": 9.6, "ii": 2.6, "iii": 11.7, "iv": 1.4},
    "P06_05": {"scale": 4.3, "strokes": 62, "i": 12.5, "ii": 1.9, "iii": 11.4, "iv": 3.3},
    "P09_02": {"scale": 15.1, "strokes": 306, "i": 107.6, "ii": 5.7, "iii": 5.1, "iv": 185.8},
    "P09_04": {"scale": 36.1, "strokes": 402, "i": 284.5, "ii": 37.8, "iii": 159.9, "iv": 101.1},
    "P10_02": {"scale": 15.1, "strokes": 50, "i": 7.3, "ii": 6.2, "iii": 11.0, "iv": 1.9},
    "P10_03": {"scale": 8.1, "strokes": 70, "i": 13.9, "ii": 2.5, "iii": 3.9, "iv": 2.8},
}
PAPER_MACHINE = "Apple M1, 8-core CPU, 16 GB"
