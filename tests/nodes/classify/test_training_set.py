from __future__ import annotations

import numpy as np
import pytest

from nodes.classify.training_set import training_set
from nodes.features.feature_table import FeatureTable


def test_stacks_sorted_sketches_without_noise(tables):
    shuffled = dict(reversed(list(tables.items())))
    data = training_set(shuffled)
    assert data.sketches == tuple(sorted(tables))
    assert data.n_strokes == 6 * 40 and data.noise_excluded == 6 * 2
    assert set(np.unique(data.label)) == {0, 1}
    first = tables["S00"]
    np.testing.assert_array_equal(data.values[:40], first.values[first.label >= 0])
    np.testing.assert_array_equal(data.stroke_id[:40], first.stroke_id[first.label >= 0])
    assert (data.sketch[:40] == 0).all() and (data.sketch[-40:] == 5).all()
    assert data.digests[0] == first.digest()


def test_content_hash_follows_the_data(tables):
    a = training_set(tables).content_hash
    assert training_set(dict(tables)).content_hash == a
    t = tables["S03"]
    values = t.values.copy()
    values[0, 0] += 1e-9
    changed = {**tables, "S03": FeatureTable(t.names, values, t.stroke_id, t.label, t.geo, t.sty, t.missing)}
    assert training_set(changed).content_hash != a


def test_columns_by_name(tables):
    data = training_set(tables)
    np.testing.assert_array_equal(data.columns(("Length",))[:, 0], data.values[:, data.names.index("Length")])
    with pytest.raises(ValueError, match="unknown \\['Lenght'\\]"):
        data.columns(("Lenght",))


@pytest.mark.parametrize(
    "change, match",
    [
        ("empty", "at least one feature table"),
        ("unlabelled", "sketch S01: expected a labelled feature table"),
        ("names", "sketch S01: expected features"),
    ],
)
def test_rejects(tables, change, match):
    t = tables["S01"]
    if change == "empty":
        bad = {}
    elif change == "unlabelled":
        bad = {**tables, "S01": FeatureTable(t.names, t.values, t.stroke_id, None, t.geo, t.sty, t.missing)}
    else:
        names = ("X",) + t.names[1:]
        bad = {**tables, "S01": FeatureTable(names, t.values, t.stroke_id, t.label, t.geo, t.sty, t.missing)}
    with pytest.raises(ValueError, match=match):
        training_set(bad)
