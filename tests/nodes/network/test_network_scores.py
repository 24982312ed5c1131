from __future__ import annotations

import pytest

from nodes.network.network_scores import MEAN_KEYS, network_scores


def _row(value):
    return {k: value for k in MEAN_KEYS}


def test_means_over_sketches_and_rows_sorted_by_id():
    result = network_scores({"b": _row(1.0), "a": _row(0.5)})
    assert all(result[k] == pytest.approx(0.75) for k in MEAN_KEYS)
    assert [r["id"] for r in result["sketches"]] == ["a", "b"] and result["n_sketches"] == 2


@pytest.mark.parametrize("evaluations, match", [({}, "at least one"), ({"a": {"edge_f1": 1.0}}, "got none for")])
def test_rejects(evaluations, match):
    with pytest.raises(ValueError, match=match):
        network_scores(evaluations)
