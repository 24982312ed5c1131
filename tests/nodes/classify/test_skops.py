from __future__ import annotations

import io
import zipfile

import numpy as np

from nodes.classify._estimators import make_estimator
from nodes.classify._skops import dump_model, load_model


def _fit(seed=0):
    rng = np.random.default_rng(0)
    X = rng.normal(size=(120, 3))
    y = (X[:, 0] > 0).astype(int)
    return make_estimator("RF", seed=seed).set_params(clf__n_estimators=5).fit(X, y), X


def test_same_model_same_bytes_and_it_round_trips():
    a, X = _fit()
    b, _ = _fit()
    data = dump_model(a)
    assert dump_model(b) == data  # skops alone names files after id() and stamps the time
    again = load_model(data)
    np.testing.assert_array_equal(again.predict_proba(X), a.predict_proba(X))


def test_a_different_model_gives_different_bytes():
    assert dump_model(_fit(0)[0]) != dump_model(_fit(1)[0])


def test_archive_holds_only_the_schema_and_arrays_with_fixed_timestamps():
    data = dump_model(_fit()[0])
    with zipfile.ZipFile(io.BytesIO(data)) as z:
        assert "schema.json" in z.namelist()
        assert all(i.date_time == (1980, 1, 1, 0, 0, 0) for i in z.infolist())
        assert all(n == "schema.json" or n.endswith(".npy") for n in z.namelist())


def test_the_same_bytes_are_loaded_once_per_process():
    data = dump_model(_fit(2)[0])
    first = load_model(np.frombuffer(data, np.uint8))
    assert load_model(bytes(data)) is first  # an array or bytes of the same content: one estimator
    assert load_model(dump_model(_fit(3)[0])) is not first
