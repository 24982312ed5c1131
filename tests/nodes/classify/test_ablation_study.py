from __future__ import annotations

import pytest

from nodes.classify.ablation_study import ablation_study
from nodes.classify.training_set import training_set

SMALL = {"rf_n_estimators": (10,), "rf_min_samples_leaf": (1, 3), "xgbrf_n_estimators": (10,), "xgbrf_max_depth": (3,)}


@pytest.fixture
def result(tables, relevance):
    return ablation_study(training_set(tables), relevance, cv_folds=2, test_size=0.34, **SMALL)


def test_sixteen_configurations_train_and_test(result):
    keys = {(r["protocol"], r["model"], r["subset"]) for r in result["rows"]}
    assert len(keys) == 16 and len(result["rows"]) == 32 and len(result["configs"]) == 16
    assert {r["split"] for r in result["rows"]} == {"train", "test"}
    for r in result["rows"]:
        assert all(0.0 <= r[m] <= 1.0 for m in ("accuracy", "precision", "recall"))
    # the fixture separates the types in every subset: a broken pipeline would sit near 0.5
    assert min(r["accuracy"] for r in result["rows"]) > 0.9


def test_sketch_split_holds_whole_sketches_out(result, tables):
    split = result["splits"]["sketch_split"]
    assert 1 <= len(split["test_sketches"]) < len(tables)
    assert split["n_test"] == 40 * len(split["test_sketches"])
    stroke = result["splits"]["stroke_split"]
    assert stroke["n_train"] + stroke["n_test"] == 240 and len(stroke["test_sketches"]) == len(tables)


def test_grid_choice_is_recorded(result):
    for c in result["configs"]:
        assert c["best_params"]["n_estimators"] == 10
        assert set(c["best_params"]) in ({"n_estimators", "min_samples_leaf"}, {"n_estimators", "max_depth"})
        assert 0.0 <= c["cv_accuracy"] <= 1.0


def test_deterministic_in_seed(tables, relevance):
    data = training_set(tables)
    kwargs = {"cv_folds": 2, "protocols": ("sketch_split",), **SMALL}
    assert ablation_study(data, relevance, **kwargs) == ablation_study(data, relevance, n_jobs=1, **kwargs)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"protocols": ("kfold",)}, "expected protocols from"),
        ({"models": ("SVM",)}, "models from"),
        ({"test_size": 1.0}, "0 < test_size < 1"),
        ({"cv_folds": 1}, "cv_folds >= 2"),
        ({"rf_n_estimators": ()}, "at least one value for rf_n_estimators"),
    ],
)
def test_rejects(tables, relevance, kwargs, match):
    with pytest.raises(ValueError, match=match):
        ablation_study(training_set(tables), relevance, **{**SMALL, **kwargs})
