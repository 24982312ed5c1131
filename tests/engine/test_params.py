from __future__ import annotations

from typing import Literal

import pytest

from s2s_graph.errors import ParameterError
from s2s_graph.params import coerce, overrides_from, resolve


@pytest.mark.parametrize(
    "value, annotation, expected",
    [
        ("3", int, 3),
        (3, float, 3.0),
        ("2.5", float, 2.5),
        (True, bool, True),
        ("[1, 2]", tuple[int, ...], (1, 2)),
        ("1,2", tuple[int, ...], (1, 2)),
        ("", tuple[int, ...], ()),
        ("50", tuple[int, ...], (50,)),  # `--set n.p=50` for a sequence parameter
        ("0.5", list[float], [0.5]),
        ("a", Literal["a", "b"], "a"),
        (None, float | None, None),
        (2, float | None, 2.0),
    ],
)
def test_coerce(value, annotation, expected):
    from s2s_graph.params import _literal

    raw = _literal(value) if isinstance(value, str) and annotation is not str else value
    assert coerce(raw, annotation, "n.p") == expected


@pytest.mark.parametrize(
    "value, annotation, match",
    [
        ("x", int, "n.p: expected an integer, got 'x'"),
        (1.5, int, "expected an integer, got 1.5"),
        (True, float, "expected a number, got True"),
        (1, bool, "expected true or false, got 1"),
        ("c", Literal["a", "b"], r"expected one of \['a', 'b'\], got 'c'"),
        ((1, 2, 3), tuple[int, int], "expected 2 values, got 3"),
    ],
)
def test_coerce_rejects(value, annotation, match):
    with pytest.raises(ParameterError, match=match):
        coerce(value, annotation, "n.p")


@pytest.mark.parametrize(
    "sets, match",
    [
        (["smoth.window=3"], r"unknown node 'smoth' \(did you mean 'smooth'"),
        (["smooth.windw=3"], r"no parameter 'windw' \(did you mean 'window'"),
        (["smooth.window=three"], "smooth.window: expected an integer, got 'three'"),
        (["smooth=3"], "expected NODE.PARAM=VALUE"),
    ],
)
def test_resolve_rejects_unknown_and_mistyped(job, sets, match):
    with pytest.raises(ParameterError, match=match):
        resolve(job, overrides_from(sets))


def test_toml_and_set_merge(job, tmp_path):
    toml = tmp_path / "p.toml"
    toml.write_text("[smooth]\nwindow = 9\n[scale]\nfactor = 2\n")
    params = resolve(job, overrides_from(["smooth.window=3"], str(toml)))
    assert params["smooth"]["window"] == 3  # --set wins
    assert params["scale"]["factor"] == 2.0 and isinstance(params["scale"]["factor"], float)
    assert params["clip"]["max_abs"] == 100.0  # defaults fill the rest


def test_bad_toml(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("smooth = 3\n")
    with pytest.raises(ParameterError, match="expected a table"):
        overrides_from((), str(bad))


def _scaled(x: float, *, factor: float = 2.0, offset: float = 0.0) -> float:
    return x * factor + offset


def test_node_params_override_the_function_defaults_and_set_still_wins():
    from s2s_graph.node import node
    from s2s_graph.pipeline import Job, Pipeline, Value

    plain = node(_scaled, inputs="x", outputs="y")
    variant = node(_scaled, inputs="x", outputs="z", name="scaled_variant", params={"factor": 5.0})
    assert plain.defaults()["factor"] == 2.0 and variant.defaults()["factor"] == 5.0
    job = Job("p", Pipeline([plain, variant], sources=["x"]), lambda: {"a": {"x": Value(1.0)}}, "test")
    assert resolve(job, {})["scaled_variant"]["factor"] == 5.0
    assert resolve(job, {"scaled_variant": {"factor": 7.0}})["scaled_variant"]["factor"] == 7.0


def test_node_params_reject_unknown_names_with_a_suggestion():
    from s2s_graph.errors import PipelineError
    from s2s_graph.node import node

    with pytest.raises(PipelineError, match=r"got unknown 'factr' \(did you mean 'factor'\?\)"):
        node(_scaled, inputs="x", outputs="y", params={"factr": 1.0})
