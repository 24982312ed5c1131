from __future__ import annotations

import numpy as np

from nodes.classify.all_shape_types import all_shape_types
from tests.nodes.features.helpers import line, make_sketch


def test_every_stroke_is_shape_with_certainty():
    sketch = make_sketch([line((0, 0, 0), (1, 0, 0), 5), line((0, 0, 0), (0, 1, 0), 5), line((0, 0, 1), (1, 1, 1), 5)])
    types = all_shape_types(sketch)
    assert types.predicted.tolist() == [1, 1, 1] and types.stroke_id.tolist() == sketch.stroke_id.tolist()
    assert np.all(types.p_shape == 1.0) and not types.fallback.any() and types.model == "all strokes Shape"
    types.stroke_id[0] = 99
    assert sketch.stroke_id[0] == 0  # its own copy of the ids
