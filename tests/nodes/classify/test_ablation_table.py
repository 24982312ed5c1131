from __future__ import annotations

import pytest

from nodes.classify.ablation_configuration import ablation_configuration
from nodes.classify.ablation_configurations import ablation_configurations
from nodes.classify.ablation_table import ablation_table
from nodes.classify.training_set import training_set

from .conftest import ablation_in_process

SMALL = {"rf_n_estimators": (10,), "rf_min_samples_leaf": (1, 3), "xgbrf_n_estimators": (10,), "xgbrf_max_depth": (3,)}


@pytest.fixture
def result(tables, relevance):
    return ablation_in_process(training_set(tables), relevance, cv_folds=2, test_size=0.34, **SMALL)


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
    assert ablation_in_process(data, relevance, **kwargs) == ablation_in_process(data, relevance, n_jobs=2, **kwargs)


def test_each_configuration_carries_only_its_models_grid():
    configs = ablation_configurations(**{**SMALL, "xgbrf_max_depth": (3, 4)})
    assert len(configs) == 16
    rf, xgb = configs["stroke_split RF GEO"]["grid"], configs["sketch_split XGBRF GEO&STY"]["grid"]
    assert rf == {"clf__n_estimators": [10], "clf__min_samples_leaf": [1, 3]}
    assert xgb == {"clf__n_estimators": [10], "clf__max_depth": [3, 4]}


def test_a_subset_without_features_has_no_rows_but_its_split(tables, relevance):
    data = training_set(tables)
    nothing = {**relevance, "rows": [{**r, "significant": r["geo"] and not r["sty"]} for r in relevance["rows"]]}
    config = ablation_configurations(protocols=("sketch_split",), models=("RF",), **SMALL)["sketch_split RF STY"]
    result = ablation_configuration(data, nothing, config, cv_folds=2)
    assert result["rows"] == [] and result["config"] is None and result["split"]["n_test"] > 0


def test_the_table_rejects_results_of_two_seeds(tables, relevance):
    data = training_set(tables)
    configs = ablation_configurations(protocols=("sketch_split",), models=("RF",), **SMALL)
    results = {k: ablation_configuration(data, relevance, c, cv_folds=2, seed=i % 2)
               for i, (k, c) in enumerate(list(configs.items())[:2])}
    with pytest.raises(ValueError, match=r"expected results of one seed, got seeds \[0, 1\]"):
        ablation_table(data, relevance, results)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"protocols": ("kfold",)}, r"expected protocols in \('stroke_split', 'sketch_split'\) for every element"),
        ({"protocols": ()}, "expected protocols to hold at least one value, got ()"),
        ({"models": ("SVM",)}, r"expected models in \('RF', 'XGBRF'\) for every element, got \('SVM',\)"),
        ({"rf_n_estimators": ()}, "expected rf_n_estimators to hold at least one value"),
        ({"xgbrf_max_depth": (0, 3)}, r"expected xgbrf_max_depth >= 1 for every element, got \(0, 3\)"),
    ],
)
def test_listing_rejects(kwargs, match):
    with pytest.raises(ValueError, match=match):
        ablation_configurations(**{**SMALL, **kwargs})


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"test_size": 1.0}, r"expected test_size in \(0, 1\), got 1.0"),
        ({"test_size": float("nan")}, r"expected test_size in \(0, 1\), got nan"),
        ({"cv_folds": 1}, "expected cv_folds >= 2, got 1"),
        ({"n_jobs": 0}, "expected n_jobs >= 1, got 0"),
    ],
)
def test_configuration_rejects(tables, relevance, kwargs, match):
    config = ablation_configurations(**SMALL)["stroke_split RF GEO"]
    with pytest.raises(ValueError, match=match):
        ablation_configuration(training_set(tables), relevance, config, **kwargs)


def test_doctests():
    import doctest

    import nodes.classify.ablation_configurations as module

    result = doctest.testmod(module)
    assert result.attempted > 0 and result.failed == 0
