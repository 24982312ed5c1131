"""Models as bytes: skops (no pickle), made byte-reproducible.

skops names its array files and object ids after ``id()`` of the Python objects and stamps
the zip entries with the current time, so two dumps of the same model differ. Hand-written
because no library does it: ids are renumbered in order of first appearance in the schema
and the archive is rewritten with fixed timestamps, which keeps skops' own loader working.
"""
from __future__ import annotations

import functools
import io
import re
import zipfile
from typing import Any

#: The one type skops does not trust by default that our forests need. Safe here: the bytes
#: come from our own content-addressed store, whose digests are checked on every cache hit.
TRUSTED = ["sklearn.tree._tree.Tree"]
_ID = re.compile(rb'("__id__": )(\d+)|"(\d+)\.npy"')


def dump_model(estimator: Any) -> bytes:
    """skops bytes of *estimator*, identical for identical models."""
    import skops.io as sio

    source = zipfile.ZipFile(io.BytesIO(sio.dumps(estimator)))
    schema = source.read("schema.json")
    ranks: dict[bytes, int] = {}

    def rank(number: bytes) -> bytes:
        return str(ranks.setdefault(number, len(ranks) + 1)).encode()

    def renumber(m: re.Match[bytes]) -> bytes:
        if m.group(2) is not None:
            return m.group(1) + rank(m.group(2))
        return b'"' + rank(m.group(3)) + b'.npy"'

    schema = _ID.sub(renumber, schema)
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w", compression=zipfile.ZIP_DEFLATED) as target:
        entries = {"schema.json": schema}
        for name in source.namelist():
            if name != "schema.json":
                stem = name.removesuffix(".npy").encode()
                entries[f"{rank(stem).decode()}.npy" if name.endswith(".npy") else name] = source.read(name)
        for name in sorted(entries):
            info = zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            target.writestr(info, entries[name])
    return out.getvalue()


def load_model(data: bytes) -> Any:
    """The estimator back from :func:`dump_model` bytes (skops' audited loader).

    Kept per process, keyed by the bytes themselves (the same bytes give the same estimator, so
    the cache cannot change a result): a worker classifying many sketches loads each fold's
    model once. Callers only predict with it, never refit it.
    """
    return _load(bytes(data))


@functools.lru_cache(maxsize=16)
def _load(data: bytes) -> Any:
    import skops.io as sio

    return sio.loads(data, trusted=TRUSTED)
