from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from s2s_graph.errors import CorruptArtifactError, StoreError
from s2s_graph.store import MARKER, Store


def _chunk_files(store: Store, h: str) -> list[Path]:
    base = Path(store.object_path(h))
    return [p for p in base.rglob("*") if p.is_file() and p.name not in (MARKER, "zarr.json")]


def test_put_publishes_under_content_hash_with_marker(store):
    h = store.put(np.arange(10.0))
    base = Path(store.object_path(h))
    assert (base / MARKER).exists() and (base / "zarr.json").exists()
    assert store.check(h)
    assert not any(Path(store.path("tmp")).glob("*"))  # nothing left under tmp/


def test_missing_marker_is_detected(store):
    h = store.put(np.arange(10.0))
    os.remove(Path(store.object_path(h)) / MARKER)
    assert not store.check(h)
    with pytest.raises(CorruptArtifactError, match="commit marker missing"):
        store.load(h)
    assert store.put(np.arange(10.0)) == h and store.check(h)  # rewritten


def test_flipped_chunk_byte_is_detected_without_decoding(store):
    h = store.put(np.arange(1000.0))
    chunk = _chunk_files(store, h)[0]
    data = bytearray(chunk.read_bytes())
    data[len(data) // 2] ^= 0xFF
    chunk.write_bytes(bytes(data))
    assert not store.check(h)
    assert store.check(h, verify="marker")  # the cheap mode only looks for the marker
    with pytest.raises(CorruptArtifactError, match="digest"):
        store.load(h)


def test_truncated_chunk_is_detected(store):
    h = store.put(np.arange(1000.0))
    chunk = _chunk_files(store, h)[0]
    chunk.write_bytes(chunk.read_bytes()[:5])
    with pytest.raises(CorruptArtifactError):
        store.load(h)


def test_key_records_roundtrip_and_torn_files_are_absent(store):
    store.put_key("ab" * 16, {"outputs": {"x": "1"}})
    assert store.get_key("ab" * 16)["outputs"] == {"x": "1"}
    Path(store.key_path("cd" * 16)).parent.mkdir(parents=True, exist_ok=True)
    Path(store.key_path("cd" * 16)).write_text('{"outputs": ')  # torn write
    assert store.get_key("cd" * 16) is None


def test_memory_store_roundtrip(memory_store):
    h = memory_store.put({"a": np.arange(3).tolist()})
    assert memory_store.load(h) == {"a": [0, 1, 2]}
    assert list(memory_store.iter_objects()) == [h]


def test_bad_verify_mode():
    with pytest.raises(StoreError, match="expected verify in"):
        Store("memory://x", verify="sometimes")


def test_same_bytes_in_two_stores(tmp_path, memory_store):
    local = Store(str(tmp_path / "s"))
    value = np.linspace(0, 1, 257)
    assert local.put(value) == memory_store.put(value)


@pytest.mark.parametrize("kind", ["local", "file-url", "memory"])
def test_artifacts_are_plain_zarr_groups(tmp_path, kind):
    url = {"local": str(tmp_path / "s"), "file-url": f"file://{tmp_path}/s", "memory": f"memory://z-{kind}-{id(tmp_path)}"}
    store = Store(url[kind])
    h = store.put(np.arange(6.0).reshape(2, 3))
    group = store.open_zarr(h)
    assert group.attrs["s2s_type"] == "ndarray"
    assert np.array_equal(group["data"][...], np.arange(6.0).reshape(2, 3))
    assert group.metadata.zarr_format == 3
