from __future__ import annotations

import io

from s2s_graph.progress import Progress


def test_plain_lines_when_not_a_terminal():
    out = io.StringIO()
    p = Progress(20, stream=out)
    p.add("cached", 10)
    for _ in range(10):
        p.add("computed")
    p.close()
    lines = out.getvalue().splitlines()
    assert "\r" not in out.getvalue()
    assert lines[-1] == "s2s: 20/20 executions (cached 10, computed 10)"
    assert len(lines) <= 12  # about one line per tenth, not one per execution


def test_bar_on_a_terminal():
    out = io.StringIO()
    p = Progress(4, stream=out, bar=True)
    for status in ("cached", "computed", "failed", "computed"):
        p.add(status)
    p.close()
    text = out.getvalue()
    assert text.startswith("\r[") and text.endswith("\n")
    assert "4/4 executions (cached 1, computed 2, failed 1)" in text


def test_disabled_prints_nothing():
    out = io.StringIO()
    p = Progress(3, stream=out, enabled=False)
    p.add("computed", 3)
    p.close()
    assert out.getvalue() == ""
