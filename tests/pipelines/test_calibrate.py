"""``calibrate`` on two simulated sketches (from the dataset job's store) and two real CASSIE sketches."""
from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from pipelines.calibrate import calibrate_job
from pipelines.dataset import dataset_job
from s2s_graph.cli import main
from s2s_graph.executor import Scheduler, run
from s2s_graph.store import Store

#: The CASSIE tuning set beside the repository (never copied into it).
TUNING = Path(__file__).resolve().parents[2].parent / "shared" / "datasets" / "cassie-tuning"
SIMULATED = ("P01_01", "P02_03")
REAL = ("01-2-2", "04-1-1")  # the smallest, and one with a stroke the graph has no segment for


@pytest.fixture(scope="module")
def simulated(tmp_path_factory):
    store = Store(str(tmp_path_factory.mktemp("calibrate") / "store"))
    record = run(dataset_job(), store, {"items": {"only": SIMULATED}}, scheduler=Scheduler("sync"), progress=False,
                 targets=("sketch",))
    sketches = {e["item"]: e["outputs"]["sketch"] for e in record["executions"] if e["node"] == "simulate_sketch"}
    assert sorted(sketches) == sorted(SIMULATED)
    return store, sketches


def test_simulated_sketches_are_measured_from_the_store(simulated):
    store, sketches = simulated
    record = run(calibrate_job(), store, {"items": {"sketches": sketches, "directory": ""}},
                 scheduler=Scheduler("sync"), progress=False)
    assert record["summary"]["failed"] == 0
    table = store.load(next(e["outputs"]["calibration"] for e in record["executions"]
                            if e["node"] == "compare_statistics"))
    assert table["deviation_mean"]["simulated"]["n"] > 50 and table["deviation_mean"]["real"]["n"] == 0
    assert table["overshoot_share"]["simulated"]["n"] == 2  # one per sketch
    assert 0 < table["deviation_mean"]["simulated"]["median"] < 0.05
    again = run(calibrate_job(), store, {"items": {"sketches": sketches, "directory": ""}},
                scheduler=Scheduler("sync"), progress=False)
    assert again["summary"]["computed"] == 0  # cached


def test_cli_compares_simulated_and_real(simulated, tmp_path, capsys):
    real = _real_folder(tmp_path)
    store, _ = simulated
    png = tmp_path / "calibrate.png"
    args = ["dataset", "calibrate", "--store", store.url, "--scheduler", "sync", "--real", str(real),
            "--set", f"items.only={','.join(SIMULATED)}", "--set", "stroke_statistics.reach=0.3"]
    assert main([*args, "--json", "-o", str(png)]) == 0
    table = json.loads(capsys.readouterr().out)
    row = table["deviation_mean"]
    assert row["real"]["n"] == 16 + 23 - 1 and row["simulated"]["n"] > 50  # every real stroke with segments
    assert row["ratio"]["median"] == pytest.approx(row["simulated"]["median"] / row["real"]["median"])
    assert table["speed"]["real"]["n"] == 0 and table["speed"]["ratio"]["median"] is None
    assert table["overshoot_share"]["real"]["n"] == 2
    assert png.read_bytes()[:4] == b"\x89PNG"
    assert main(args) == 0
    text = capsys.readouterr().out
    assert "| statistic | real median | real p90 | sim median | sim p90 |" in text
    assert "| speed |" in text and "2 sketches" in text


def test_cli_rejects_an_unknown_node(simulated, capsys):
    store, _ = simulated
    assert main(["dataset", "calibrate", "--store", store.url, "--set", "stroke_statistic.reach=1"]) == 2
    assert "stroke_statistics" in capsys.readouterr().err


def _real_folder(tmp_path: Path) -> Path:
    if not (TUNING / "sketch_graph").is_dir():
        pytest.skip(f"CASSIE tuning set not found at {TUNING}")
    real = tmp_path / "real"
    for folder in ("sketch_history", "sketch_graph"):
        (real / folder).mkdir(parents=True)
        for stem in REAL:  # links, not copies
            os.symlink(TUNING / folder / f"{stem}.json", real / folder / f"{stem}.json")
    return real


def test_real_statistics_in_process_and_items(tmp_path):
    from pipelines.calibrate import calibrate_items, real_statistics

    real = _real_folder(tmp_path)
    stats = real_statistics(real)
    assert [s.sketch_id for s in stats] == list(REAL) and {s.source for s in stats} == {"cassie_graph"}
    assert sorted(calibrate_items(directory=str(real), only_real=(REAL[1],))) == [REAL[1]]
    assert calibrate_items(sketches={"P01_01": "ab" * 32}, directory="")["P01_01"]["sketch_file"].value is None
